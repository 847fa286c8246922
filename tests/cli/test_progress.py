"""Progress where it runs: on a file or a pipe (pytest's captured stderr is
one), a few plain lines, never a bar's carriage returns."""

from drakeloop.cli._common import ProgressBar


def test_progress_on_a_file_is_a_line_per_tenth(capsys):
    with ProgressBar(total=200, desc="fitting", unit="fit") as bar:
        for i in range(200):
            bar.set_postfix_str(f"round {i // 100 + 1}")
            bar.update(1)
    err = capsys.readouterr().err
    assert "\r" not in err
    lines = err.splitlines()
    # started, 10 % … 90 %, done
    assert len(lines) == 11, err
    assert lines[0].startswith("fitting: started")
    assert lines[1].startswith("fitting: 20/200 fit (10%)")
    assert lines[-1].startswith("fitting: done, 200 fit") and "[round 2]" in lines[-1]


def test_a_total_set_late_and_growing_still_gives_few_lines(capsys):
    """The gap verb learns its total round by round."""
    with ProgressBar(desc="fitting candidates", unit="fit") as bar:
        done = 0
        for round_ in range(1, 6):
            bar.total = 30 * round_
            for _ in range(30):
                done += 1
                bar.update(done - bar.n)
    lines = capsys.readouterr().err.splitlines()
    assert 2 <= len(lines) <= 12, lines


def test_an_unused_bar_prints_nothing(capsys):
    with ProgressBar(total=10, desc="never"):
        pass
    assert capsys.readouterr().err == ""
