"""Parameters of the floating-base estimator and its contact detector (``controller.estimator`` to be).

Declared with :func:`wpgen.params.param`, ready for the integrator to hook into the scenario schema.

Contact thresholds. BLF's iCubGazeboV2_5 estimator (iDynTree's Schmitt trigger on the foot's normal force)
makes a contact at 170 N held 0.05 s and breaks it at 75 N held 0.02 s. iCub weighs m g = 324 N: 170 N is
52 % of it, more than a foot carries in a symmetric double support (162 N), so that detector flags a foot
"in contact" only once it holds most of the weight -- a choice for switching the odometry's fixed foot,
wrong for a controller's contact flag (a landed, planted foot would read "not in contact" for half of the
double support). wpgen's defaults: make at 100 N (31 % of m g), break at 50 N (15 %). Both are far from
what a swing foot reads (its F/T carries the 3.8 N foot link, a few N of inertia, the sensor's offset of a
few N and 0.25 N of noise) and from a loaded foot's 160-324 N; the 50 N hysteresis band is 200 times the
noise. The dwell times are iDynTree's: 0.05 s to make (an impact's bounces are shorter), 0.02 s to break.
"""

from __future__ import annotations

from dataclasses import dataclass

from wpgen.params import param


@dataclass(frozen=True)
class EstimatorParams:
    """Contact detection and the complementary filter of :class:`~wpgen.estimation.base.FloatingBaseEstimator`."""

    contact_make_force: float = param(100.0, "N", "Schmitt trigger: a foot's normal force must reach this to make "
                                      "contact (31 % of iCub's 324 N; BLF's iCub 170 N; see the module docstring)",
                                      bounds=(0.0, 1e4, False))
    contact_make_time: float = param(0.05, "s", "... held this long (iDynTree/BLF make time)", bounds=(0.0, 1.0, True))
    contact_break_force: float = param(50.0, "N", "Schmitt trigger: below this the contact breaks (15 % of m g; "
                                       "BLF's iCub 75 N)", bounds=(0.0, 1e4, True))
    contact_break_time: float = param(0.02, "s", "... held this long (iDynTree/BLF break time)", bounds=(0.0, 1.0, True))
    kinematic_orientation_time: float = param(0.02, "s", "time constant of the base orientation's pull towards legged "
                                              "odometry's (stance feet flat and fixed) against the gyro's integral; "
                                              "<= the 10 ms period: odometry's alone", bounds=(0.0, 100.0, True))
    kinematic_tilt_time: float | None = param(None, "s", "the same pull for the base roll and pitch alone (None: "
                                             "kinematic_orientation_time): longer, the gyro follows a stance foot that "
                                             "rocks on its edge", bounds=(0.0, 100.0, True))
    imu_tilt_time: float = param(0.0, "s", "time constant of the base roll/pitch's pull towards the IMU filter's; "
                                 "0: unused (measured: its 0.5 deg static error is worse than flat stance feet, "
                                 "a 1 deg tilt moves the CoM 9 mm)", bounds=(0.0, 1e4, True))
    gyro_weight: float = param(0.5, "-", "share of the gyroscope (bias-corrected) in the base angular velocity while "
                               "a foot stands; the rest from the encoders' velocities through the stance legs; 1 in "
                               "flight", bounds=(0.0, 1.0, True))
    gyro_bias_time: float = param(2.0, "s", "time constant of the gyroscope bias estimate (gyro minus legged "
                                  "odometry's angular velocity while a foot stands); 0: no bias estimate",
                                  bounds=(0.0, 1e4, True))
    slip_yaw_gate: float | None = param(None, "rad", "a pinned foot whose yaw, against the IMU filter's yaw, has "
                                        "changed by more than this (plus slip_yaw_walk) since it was pinned is turning "
                                        "on the floor: its pinned yaw follows the IMU beyond the gate (legged odometry "
                                        "cannot see a stance foot's slip about the normal); None: never re-pinned. "
                                        "Measured with 0.001 (icub, 10 ms, seeds 0-4): torque brisk_straight, whose "
                                        "stance feet turn 0.6-5.4 deg a stance, walks 3 of 5 (1 of 5 without); "
                                        "position mode drifts more (mean CoM RMS up on 11 of 12 walks, 3 of 60 runs "
                                        "lost or fallen against 1), so off by default",
                                        bounds=(0.0, 1.0, True))
    slip_yaw_walk: float = param(0.0, "rad/sqrt(s)", "the slip gate grows by this times sqrt(time since the foot was "
                                 "pinned [s]): room for the IMU filter's yaw random walk (measured with 0.002)",
                                 bounds=(0.0, 1.0, True))
    pin_from_kinematics: bool = param(True, "-", "a foot making contact is pinned through the legs from the most "
                                      "loaded pinned foot (T_world_new = T_world_old T_old_new, BLF's switch); false: "
                                      "from the fused base estimate (the gyro's noise then enters the new foot's yaw)")
    keep_last_stance: bool = param(True, "-", "when every foot's contact breaks, the last pinned feet stay pinned "
                                   "(walking never leaves the floor; measured: a fast walk's loaded foot reads below "
                                   "the break force for 10-80 ms of a double support); false: no contact is a flight, "
                                   "the accelerometer integrated")
    flat_floor: bool = param(True, "-", "a foot making contact is put flat (roll = pitch = 0) at the floor height of "
                             "the initial feet (the scenes' floor is flat); false: its pose from odometry as it is")


__all__ = ["EstimatorParams"]
