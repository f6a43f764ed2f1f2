This is not a URDF file.
Just some text, maybe a README saved with the wrong name.
