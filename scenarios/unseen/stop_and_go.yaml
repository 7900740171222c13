name: stop_and_go
description: >
  Unseen walk (issue 17, sensing study): the joystick pressed and released abruptly three times (1 s ramps),
  standing 3 s between walks; the robot must stop in double support and start again from rest.
robot: icub
duration: 36.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 7.0, x: 1.0, y: 0.0}
    - {t: 8.0, x: 0.0, y: 0.0}
    - {t: 11.0, x: 0.0, y: 0.0}
    - {t: 12.0, x: 1.0, y: 0.0}
    - {t: 18.0, x: 1.0, y: 0.0}
    - {t: 19.0, x: 0.0, y: 0.0}
    - {t: 22.0, x: 0.0, y: 0.0}
    - {t: 23.0, x: 0.6, y: 0.4}
    - {t: 29.0, x: 0.6, y: 0.4}
    - {t: 30.0, x: 0.0, y: 0.0}
