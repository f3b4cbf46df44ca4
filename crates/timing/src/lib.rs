//! Time parameterisation of joint-space paths: not yet implemented, see issue 5.
