//! Kinematic chains (DH and URDF) and the JAKA C5: not yet implemented, see issue 4.
