"""The iCub in MuJoCo: the scene, the sensors, the plant, the closed-loop runner, pictures.

(``wpgen/__init__.py`` makes EGL MuJoCo's OpenGL platform where no display exists.)
"""
