"""The command every actuator model takes, so that they swap.

`command` (3n,) = [q_des (n); v_des (n); τ_ff (n)] (rad, rad/s, N·m, or m, m/s, N)
and `state` (2n,) = [q; v] of the joints; output `effort` (n,).
"""


def DeclareCommandPorts(system, n):
    """Declares the `command` and `state` inputs; returns their handles."""
    return (system.DeclareVectorInputPort("command", 3 * n),
            system.DeclareVectorInputPort("state", 2 * n))


def SplitCommand(command, n):
    return command[:n], command[n:2 * n], command[2 * n:]
