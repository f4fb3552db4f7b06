//! Thrust curves and the motor catalog (owned by the atmosphere/motor helper).
