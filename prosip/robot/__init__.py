"""The 9-DoF platform: two linear axes carrying a KUKA LBR iiwa 14 R820 with a sponge holder.

Modules: ``platform`` (the one description: links, joints, frames, limits, neutral posture),
``urdf`` (the description as URDF, for Pinocchio), ``mjcf`` (the description as MJCF, for
MuJoCo), ``kinematics`` (the Pinocchio model and the tcp pose), ``ik`` (inverse kinematics
along a path), ``timing`` (time-optimal parametrization with TOPP-RA, the entry point) and its
parts: ``trajectory`` (the timed trajectory), ``path_parameter`` (s, the TCP's arc length),
``chain`` (TCP poses, speeds and torques at many states), ``toppra_problem`` (the TOPP-RA
solve and the TCP speed constraint), ``sampling`` (at the control rate), ``between_samples``
and ``limits`` (the limits, checked at and between the samples), ``shrink`` and ``slowdown``
(the two retries that bring a solution within the limits); ``planning`` (a surface motion to a
trajectory: approach, IK, timing) and ``table`` (the trajectory table and back).
"""
