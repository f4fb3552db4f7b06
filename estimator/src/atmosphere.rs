//! The 1976 U.S. Standard Atmosphere (owned by the atmosphere/motor helper).
