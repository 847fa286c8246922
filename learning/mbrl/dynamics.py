"""Learned dynamics models for MBRL: a network predicts the normalised change of
the observation, o_{t+1} = o_t + Δo (MBRL walking seed, eqs. 10–12; Nagabandi
et al. 2018), as a deterministic MLP or as a probabilistic ensemble (PETS:
Chua et al. 2018) whose members each predict a Gaussian Δo, with trajectory
sampling by a fixed member per particle (TS∞).

Inputs [o, a] and the target Δo are normalised by the mean and standard
deviation of the training data: Δo_norm = (Δo − μ) / σ. (Eq. 11 as printed,
Δo/σ − μ, is the same only for a μ taken of Δo/σ; this is the usual form.)

Both models share `Step(o, a)` (torch tensors, N × 16 and N × 8, float32; the
batch's row i uses member i mod members), `Fit`, `Save` and `Load`: a model is
its weights (`weights.npz`: network k's tensor `name` as array "k.name", read
with `allow_pickle=False`) and `model.json`, no pickle.
"""

import json
from pathlib import Path

import numpy as np
import torch

from drakeloop.errors import InputError
from drakeloop.learning.mbrl.compiled_mlp_step import CompiledMlpStep
from drakeloop.systems.compiled_function import Compiler

MODELS = ("mlp", "ensemble")
TORCH_STEP_ROWS = 1024  # rows a torch step takes at once: its hidden layer stays in
# cache (15,000 × 25 through 1 × 300: 370 ms in chunks of 1024, 523 ms at once)


class Normaliser:
    """(x − mean) / std per column; a constant column (std < 1e-8) is only
    shifted."""

    def __init__(self, mean, std):
        self.mean = np.asarray(mean, np.float32)
        std = np.asarray(std, np.float32)
        self.std = np.where(std < 1e-8, 1.0, std).astype(np.float32)

    @classmethod
    def Of(cls, data):
        data = np.asarray(data, np.float64)
        return cls(data.mean(axis=0), data.std(axis=0))

    def Apply(self, x):
        return (x - self._Like(self.mean, x)) / self._Like(self.std, x)

    def Invert(self, z):
        return z * self._Like(self.std, z) + self._Like(self.mean, z)

    @staticmethod
    def _Like(value, x):
        return torch.from_numpy(value) if isinstance(x, torch.Tensor) else value

    def ToJson(self):
        return dict(mean=self.mean.tolist(), std=self.std.tolist())

    @classmethod
    def FromJson(cls, record):
        return cls(record["mean"], record["std"])


def _Mlp(inputs, hidden, outputs):
    layers, size = [], inputs
    for width in hidden:
        layers += [torch.nn.Linear(size, width), torch.nn.ReLU()]
        size = width
    layers.append(torch.nn.Linear(size, outputs))
    return torch.nn.Sequential(*layers)


class _Model:
    """What both models share: sizes, normalisers, saving and loading."""

    kind = ""

    def __init__(self, observation_size, action_size, hidden=(300,), seed=0, **extra):
        self.observation_size, self.action_size = observation_size, action_size
        self.hidden, self.seed, self.extra = tuple(hidden), seed, extra
        torch.manual_seed(seed)
        self.nets = self._Nets()
        # MlpDynamics.Step's folded layers and their compiled step, made at first use.
        self._folded = self._compiled = None
        self.inputs = Normaliser(np.zeros(observation_size + action_size),
                                 np.ones(observation_size + action_size))
        self.targets = Normaliser(np.zeros(observation_size), np.ones(observation_size))

    def _Fitted(self, observations, actions, next_observations, keep_normalisers):
        """The normalised inputs and targets; the normalisers are taken of this
        data unless `keep_normalisers` (training on from the weights so far, as
        Kahn et al.'s code does with the statistics of its random data)."""
        x = np.concatenate([observations, actions], axis=1)
        delta = next_observations - observations
        if not keep_normalisers:
            self.inputs, self.targets = Normaliser.Of(x), Normaliser.Of(delta)
        return (torch.from_numpy(self.inputs.Apply(x).astype(np.float32)),
                torch.from_numpy(self.targets.Apply(delta).astype(np.float32)))

    @property
    def step_rows(self) -> int:
        """How many rows a planner should pass to `Step` at once."""
        return TORCH_STEP_ROWS

    def _Input(self, o, a):
        return self.inputs.Apply(torch.cat([o, a], dim=-1))

    def Save(self, folder):
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        np.savez(folder / "weights.npz", **{
            f"{k}.{name}": tensor.numpy() for k, net in enumerate(self.nets)
            for name, tensor in net.state_dict().items()})
        (folder / "model.json").write_text(json.dumps(dict(
            kind=self.kind, observation_size=self.observation_size,
            action_size=self.action_size, hidden=list(self.hidden), seed=self.seed,
            extra=self.extra, inputs=self.inputs.ToJson(),
            targets=self.targets.ToJson()), indent=1) + "\n")


class MlpDynamics(_Model):
    """f_θ(o, a) → Δo_norm, trained on eq. 12's mean squared error."""

    kind = "mlp"

    def _Nets(self):
        return [_Mlp(self.observation_size + self.action_size, self.hidden,
                     self.observation_size)]

    def Fit(self, observations, actions, next_observations, epochs=60,
            batch_size=512, learning_rate=1e-3, keep_normalisers=False) -> list[float]:
        """Adam on minibatches from the current weights (a fresh model, or one
        trained before: data aggregation warm-started); returns each epoch's
        mean loss (eq. 12)."""
        x, y = self._Fitted(observations, actions, next_observations,
                            keep_normalisers)
        (net,) = self.nets
        self._folded = None
        return _Train(net, lambda out, target: 0.5 * ((out - target) ** 2).sum(-1).mean(),
                      x, y, epochs, batch_size, learning_rate, self.seed)

    @torch.no_grad()
    def Step(self, o, a, generator=None):
        """o + Δo: in one compiled call (`CompiledMlpStep`) for a network of one
        hidden layer where there is a C++ compiler, else `TorchStep`."""
        if self._folded is None:
            self._Refold()
        if self._compiled is not None:
            return self._compiled(o, a)
        return self.TorchStep(o, a)

    @property
    def step_rows(self) -> int:
        """All of them for the compiled step (it keeps its hidden layer in
        registers, and every call costs torch's overheads once more)."""
        if self._folded is None:
            self._Refold()
        return 1 << 30 if self._compiled is not None else TORCH_STEP_ROWS

    @torch.no_grad()
    def TorchStep(self, o, a):
        """o + Δo through the network with the normalisers folded into its
        first and last layers (`_Fold`: the same map up to round-off, without the
        normalising arithmetic on every row, which cost as much as the layers)."""
        if self._folded is None:
            self._Refold()
        first_o, first_a, first_b, middle, last_w, last_b = self._folded
        h = torch.addmm(first_b, o, first_o).addmm_(a, first_a).relu_()
        for w, b in middle:
            h = torch.addmm(b, h, w).relu_()
        return torch.addmm(last_b, h, last_w).add_(o)

    def _Refold(self):
        self._folded = _Fold(self.nets[0], self.inputs, self.targets,
                             self.observation_size)
        first_o, first_a, first_b, middle, last_w, last_b = self._folded
        self._compiled = None
        if not middle and Compiler() is not None:
            try:
                self._compiled = CompiledMlpStep(first_o, first_a, first_b, last_w,
                                                 last_b)
            except ValueError:  # more observations or inputs than it takes
                pass


class EnsembleDynamics(_Model):
    """`members` networks, each on its own bootstrap resample of the data,
    predicting a Gaussian Δo_norm (mean and log-variance, the latter softly
    bounded as in PETS) trained on the Gaussian negative log-likelihood."""

    kind = "ensemble"

    def __init__(self, observation_size, action_size, hidden=(300,), seed=0, members=5):
        super().__init__(observation_size, action_size, hidden, seed, members=members)

    @property
    def members(self):
        return self.extra["members"]

    def _Nets(self):
        return [_Mlp(self.observation_size + self.action_size, self.hidden,
                     2 * self.observation_size) for _ in range(self.extra["members"])]

    def Fit(self, observations, actions, next_observations, epochs=60,
            batch_size=512, learning_rate=1e-3, keep_normalisers=False) -> list[float]:
        x, y = self._Fitted(observations, actions, next_observations,
                            keep_normalisers)
        rng = np.random.default_rng(self.seed)
        losses = []
        for k, net in enumerate(self.nets):
            rows = torch.from_numpy(rng.integers(0, len(x), len(x)))
            losses.append(_Train(net, self._Nll, x[rows], y[rows], epochs, batch_size,
                                 learning_rate, self.seed + k))
        return list(np.mean(losses, axis=0))

    def _Split(self, out):
        mean, raw = out[..., :self.observation_size], out[..., self.observation_size:]
        return mean, _BoundLogVariance(raw)

    def _Nll(self, out, target):
        mean, log_variance = self._Split(out)
        return 0.5 * (((mean - target) ** 2) * torch.exp(-log_variance)
                      + log_variance).sum(-1).mean()

    @torch.no_grad()
    def MemberMeans(self, o, a):
        """(members × N × 16): each member's mean next observation."""
        x = self._Input(o, a)
        return torch.stack([o + self.targets.Invert(self._Split(net(x))[0])
                            for net in self.nets])

    @torch.no_grad()
    def Step(self, o, a, generator=None):
        """Row i through member i mod members, a sample of its Gaussian (the
        mean when `generator` is None)."""
        x = self._Input(o, a)
        out = torch.empty_like(o)
        for k, net in enumerate(self.nets):
            mean, log_variance = self._Split(net(x[k::self.members]))
            if generator is not None:
                mean = mean + torch.exp(0.5 * log_variance) * torch.randn(
                    mean.shape, generator=generator)
            out[k::self.members] = o[k::self.members] + self.targets.Invert(mean)
        return out


@torch.no_grad()
def _Fold(net, inputs, targets, observation_size):
    """The layers of `net` as (W_o, W_a, b) of the first on raw [o, a] (W x +
    b on (x − m)/s is (W/s) x + b − (W/s) m), the middle ones' (W, b), and the
    last one's (W, b) giving raw Δo (s_t (W h + b) + m_t), the weights transposed
    for addmm; float32."""
    linears = [m for m in net if isinstance(m, torch.nn.Linear)]
    m, s = (torch.from_numpy(v).double() for v in (inputs.mean, inputs.std))
    w = linears[0].weight.double() / s
    b = linears[0].bias.double() - w @ m
    layers = [(w, b)] + [(l.weight.double(), l.bias.double()) for l in linears[1:]]
    mt, st = (torch.from_numpy(v).double() for v in (targets.mean, targets.std))
    w, b = layers[-1]
    layers[-1] = (st[:, None] * w[:observation_size], st * b[:observation_size] + mt)
    if len(layers) == 1:
        raise ValueError("the folded step needs at least one hidden layer")
    (w0, b0), *middle, (wl, bl) = [(w.T.float().contiguous(), b.float()) for w, b in layers]
    return (w0[:observation_size], w0[observation_size:], b0, middle, wl, bl)


def _BoundLogVariance(raw, low=-10.0, high=0.5):
    high_ = high - torch.nn.functional.softplus(high - raw)
    return low + torch.nn.functional.softplus(high_ - low)


def _Train(net, loss_fn, x, y, epochs, batch_size, learning_rate, seed):
    """Adam over `epochs` passes in minibatches of `batch_size` rows, or smaller
    where that leaves fewer than 8 per pass (small early datasets)."""
    batch_size = max(min(batch_size, len(x) // 8), 16)
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(net.parameters(), lr=learning_rate)
    losses = []
    for _ in range(epochs):
        order = torch.randperm(len(x), generator=generator)
        total = 0.0
        for start in range(0, len(x), batch_size):
            rows = order[start:start + batch_size]
            loss = loss_fn(net(x[rows]), y[rows])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(rows)
        losses.append(total / len(x))
    return losses


def MakeModel(kind, observation_size, action_size, hidden=(300,), seed=0):
    """A fresh model of `kind` (one of MODELS)."""
    if kind == "mlp":
        return MlpDynamics(observation_size, action_size, hidden, seed)
    if kind == "ensemble":
        return EnsembleDynamics(observation_size, action_size, hidden, seed)
    raise InputError(f"--model '{kind}': use one of {MODELS}")


def LoadModel(folder):
    """A model saved by `Save`; InputError names the file at fault."""
    folder = Path(folder)
    try:
        record = json.loads((folder / "model.json").read_text())
        kind = record["kind"]
        if kind not in MODELS:
            raise InputError(f"{folder / 'model.json'}: kind '{kind}': one of {MODELS}")
        cls = MlpDynamics if kind == "mlp" else EnsembleDynamics
        model = cls(record["observation_size"], record["action_size"],
                    record["hidden"], record["seed"], **record["extra"])
        model.inputs = Normaliser.FromJson(record["inputs"])
        model.targets = Normaliser.FromJson(record["targets"])
        weights = folder / "weights.npz"
        with np.load(weights, allow_pickle=False) as data:
            expected = {f"{k}.{name}" for k, net in enumerate(model.nets)
                        for name in net.state_dict()}
            if set(data.files) != expected:
                raise InputError(f"{weights}: holds more than tensors; not loaded (its "
                                 f"arrays are not those of model.json's {len(model.nets)} "
                                 "network(s))")
            for k, net in enumerate(model.nets):
                net.load_state_dict({name: torch.from_numpy(data[f"{k}.{name}"])
                                     for name in net.state_dict()})
    except FileNotFoundError as e:
        raise InputError(f"{e.filename}: not found (a model folder holds model.json "
                         "and weights.npz)") from None
    except (KeyError, TypeError, ValueError, RuntimeError, json.JSONDecodeError) as e:
        first = (str(e).splitlines() or [""])[0][:200]
        raise InputError(f"{folder}: not a model saved by drakeloop mbrl "
                         f"({type(e).__name__}: {first})") from None
    return model
