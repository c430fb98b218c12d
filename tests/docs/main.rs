//! The documentation against the code: relative links resolve, the README's library example is
//! the crate's doctest, and the scenario format page lists exactly the keys and values the
//! parser accepts.

mod links;
mod module_graph;
mod readme;
mod scenarios;
