//! The tipoff node and CLI.
