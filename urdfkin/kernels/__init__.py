"""The compiled kernels (numba): the only compiled implementations of FK, link poses, Jacobians and the
IK inner loops. The numpy reference (:class:`urdfkin.chain.Chain`'s ``*_reference`` methods,
:mod:`urdfkin.ik.iterative`) is the only other implementation and the oracle in tests.

Imports numpy and numba only (never chains, URDFs or the CLI). Import the modules on first use: numba
costs ~0.3 s to import, and ``import urdfkin`` must stay cheap.
"""
