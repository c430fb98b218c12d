//! The documentation against the code: relative links resolve, and the scenario format page
//! lists exactly the keys and values the parser accepts.

mod links;
mod module_graph;
mod scenarios;
