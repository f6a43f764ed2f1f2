"""From a URDF (or a robot name) to a :class:`~urdfkin.chain.Chain`, and back to check it.

- :mod:`~urdfkin.model.xml_safe`, :mod:`~urdfkin.model.intake`: safe XML and structural checks (nothing
  else reads raw XML first);
- :mod:`~urdfkin.model.robots`: robot names → files (tutorial arms, example-robot-data);
- :mod:`~urdfkin.model.loading`, :mod:`~urdfkin.model.convert`: Pinocchio model → chain (screw axes, home);
- :mod:`~urdfkin.model.validation`, :mod:`~urdfkin.model.yourdfpy_check`, :mod:`~urdfkin.model.sweep`:
  agreement with Pinocchio and yourdfpy, for one chain or every example-robot-data chain.
May import the chain layer, :mod:`urdfkin.lie`, Pinocchio and yourdfpy; never ik, viz or the CLI."""
