"""drakeloop.diagrams.contact: the arm in Cartesian contact: the impedance loop,
the QP baseline, the 1-D contact and tracking experiments."""
