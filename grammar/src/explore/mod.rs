//! The reachable state graph of a grammar's generator, explored breadth first and bounded.
//!
//! A node is a generator state (interned, so two paths to the same state meet); an edge is one
//! command with one of its triples, labelled `command / emitted terminals`. `chauffeur states`
//! prints the counts and, with `--dot`, the graph for Graphviz, so a user can see what their
//! grammar allows. This module only walks the generator's states; it does not check grammars.
//!
//! ```
//! use chauffeur_grammar::{explore, generator::Config};
//! let loaded = chauffeur_grammar::load("../scenarios/grammars/wheel.cfg").unwrap();
//! let graph = explore::explore(&loaded.grammar, &Config::default(), 10_000).unwrap();
//! assert!(!graph.truncated());
//! assert!(graph.n_states() > 1);
//! ```

mod graph;

pub use graph::{explore, Edge, StateGraph};
