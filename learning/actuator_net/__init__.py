"""Actuator nets (Hwangbo et al. 2019): learn an actuator's torque from its logs."""
