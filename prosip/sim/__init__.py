"""MuJoCo validation of a planned cleaning trajectory.

Modules: ``scene`` (the platform with a compliant sponge, actuators, and the object as one thin
prism per face near the path), ``controller`` (servoed linear axes and a task-space impedance on
the arm), ``cleaning`` (the cleaned surface and the faces near a path), ``clearance`` (the arm's
links against the whole object), ``validation`` (run the simulation and reduce it to metrics),
``metrics`` (the metrics and their JSON record) and ``report`` (a row of the validation table).
"""
