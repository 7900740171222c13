"""The iCub in MuJoCo: the scene, the sensors, the plant, pictures (the closed loop is ``wpgen/loop/``).

(``wpgen/__init__.py`` makes EGL MuJoCo's OpenGL platform where no display exists.)
"""
