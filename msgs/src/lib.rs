//! Wire messages of tipoff.
