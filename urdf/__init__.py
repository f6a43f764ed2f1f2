"""The tutorial's arms as URDF files, installed as the package ``urdfkin.arms``.

This file only makes the folder a regular package: the editable install's finder cannot import a
namespace package mapped to a folder outside ``urdfkin/`` (``urdfkin.arms`` was not importable
without it).  Resolve the files with :func:`urdfkin.model.robots.tutorial_urdf_path`.
"""
