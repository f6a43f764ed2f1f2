"""Lie groups and screws: SO(2), SE(2), SO(3), SE(3) (hat/vee, exp/log, adjoint; batched) and the unit and
general twists of the tutorial (§6, §10.4, App. B), with the one (ω, v) ↔ Pinocchio (v, ω) conversion
(:mod:`urdfkin.lie.screws`). Imports numpy and :mod:`urdfkin.errors` only: no chains, no URDFs."""
