//! The resolved grammar: symbols as dense IDs, productions as ID sequences.
//!
//! [`Grammar`] is the form every later stage works on (analysis, the generator, exploration).
//! Names are resolved once here; afterwards symbols are compared as integers. A `Grammar` is
//! only ever handed out by [`crate::load`] (or [`crate::Report`]) after it passed every check,
//! so code that holds one may rely on: every nonterminal has at least one production, every
//! command is a nonterminal, and no expansion runs forever without reaching a command.
//!
//! This module does no checking beyond name resolution; the checks are in `analysis/`.

mod lower;

pub(crate) use lower::lower;

use crate::source::{SourceFile, Span};
use rustc_hash::FxHashMap;

macro_rules! id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(u32);

        impl $name {
            /// The ID with this index.
            pub fn new(index: usize) -> $name {
                $name(index as u32)
            }

            /// The index, for indexing tables.
            pub fn as_usize(self) -> usize {
                self.0 as usize
            }
        }
    };
}

id!(
    /// A terminal, numbered in order of first appearance in the file.
    TerminalId
);
id!(
    /// A nonterminal, numbered in order of first appearance in the file.
    NonterminalId
);
id!(
    /// A production (one alternative), numbered in file order.
    ProductionId
);

/// A grammar symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Symbol {
    /// A terminal.
    Terminal(TerminalId),
    /// A nonterminal (commands included).
    Nonterminal(NonterminalId),
}

/// One alternative `lhs -> rhs`.
#[derive(Clone, Debug)]
pub struct Production {
    pub(crate) lhs: NonterminalId,
    pub(crate) rhs: Box<[Symbol]>,
    pub(crate) rhs_spans: Box<[Span]>,
    pub(crate) span: Span,
}

impl Production {
    /// The left-hand side.
    pub fn lhs(&self) -> NonterminalId {
        self.lhs
    }

    /// The right-hand side, left to right (empty for ε).
    pub fn rhs(&self) -> &[Symbol] {
        &self.rhs
    }

    /// Where each right-hand-side symbol was written.
    pub fn rhs_spans(&self) -> &[Span] {
        &self.rhs_spans
    }

    /// Where the alternative was written (zero width for ε).
    pub fn span(&self) -> Span {
        self.span
    }
}

#[derive(Clone, Debug)]
pub(crate) struct NonterminalData {
    pub(crate) name: String,
    /// First place the name appears (a left-hand side if it has one).
    pub(crate) span: Span,
    pub(crate) productions: Vec<ProductionId>,
    pub(crate) command: bool,
}

/// A context-free grammar with a start symbol and a set of command nonterminals.
#[derive(Clone, Debug)]
pub struct Grammar {
    pub(crate) source: SourceFile,
    pub(crate) terminals: Vec<String>,
    pub(crate) nonterminals: Vec<NonterminalData>,
    pub(crate) productions: Vec<Production>,
    pub(crate) start: NonterminalId,
    pub(crate) commands: Vec<NonterminalId>,
    pub(crate) terminal_names: FxHashMap<String, TerminalId>,
    pub(crate) nonterminal_names: FxHashMap<String, NonterminalId>,
}

impl Grammar {
    /// The file the grammar was read from.
    pub fn source(&self) -> &SourceFile {
        &self.source
    }

    /// The start symbol.
    pub fn start(&self) -> NonterminalId {
        self.start
    }

    /// Number of terminals.
    pub fn n_terminals(&self) -> usize {
        self.terminals.len()
    }

    /// Number of nonterminals, commands included.
    pub fn n_nonterminals(&self) -> usize {
        self.nonterminals.len()
    }

    /// All productions, in file order.
    pub fn productions(&self) -> &[Production] {
        &self.productions
    }

    /// One production.
    pub fn production(&self, id: ProductionId) -> &Production {
        &self.productions[id.as_usize()]
    }

    /// The productions of a nonterminal, in file order.
    pub fn productions_of(&self, nonterminal: NonterminalId) -> &[ProductionId] {
        &self.nonterminals[nonterminal.as_usize()].productions
    }

    /// The commands, in the order `%commands` declared them.
    pub fn commands(&self) -> &[NonterminalId] {
        &self.commands
    }

    /// Whether a nonterminal is a command.
    pub fn is_command(&self, nonterminal: NonterminalId) -> bool {
        self.nonterminals[nonterminal.as_usize()].command
    }

    /// A terminal's name, without quotes.
    pub fn terminal_name(&self, terminal: TerminalId) -> &str {
        &self.terminals[terminal.as_usize()]
    }

    /// A nonterminal's name.
    pub fn nonterminal_name(&self, nonterminal: NonterminalId) -> &str {
        &self.nonterminals[nonterminal.as_usize()].name
    }

    /// Looks a terminal up by name.
    pub fn terminal(&self, name: &str) -> Option<TerminalId> {
        self.terminal_names.get(name).copied()
    }

    /// Looks a nonterminal up by name.
    pub fn nonterminal(&self, name: &str) -> Option<NonterminalId> {
        self.nonterminal_names.get(name).copied()
    }

    /// Looks a command up by name: `None` if the name is not a declared command.
    pub fn command(&self, name: &str) -> Option<NonterminalId> {
        self.nonterminal(name).filter(|&id| self.is_command(id))
    }

    /// A symbol as written in a grammar: terminals quoted, nonterminals bare.
    pub fn symbol_text(&self, symbol: Symbol) -> String {
        match symbol {
            Symbol::Terminal(t) => {
                let name = self.terminal_name(t);
                // A terminal never holds both quotes: the parser ends it at its own quote.
                let quote = if name.contains('\'') { '"' } else { '\'' };
                format!("{quote}{name}{quote}")
            }
            Symbol::Nonterminal(n) => self.nonterminal_name(n).to_string(),
        }
    }

    /// The grammar in the text format, one line per nonterminal, in ID order. Parsing the result
    /// gives the same grammar (same names, productions, start and commands).
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!("%start {}\n", self.nonterminal_name(self.start)));
        if !self.commands.is_empty() {
            let names: Vec<_> = self
                .commands
                .iter()
                .map(|&c| self.nonterminal_name(c))
                .collect();
            out.push_str(&format!("%commands {}\n", names.join(" ")));
        }
        for (idx, data) in self.nonterminals.iter().enumerate() {
            if data.productions.is_empty() {
                continue;
            }
            let alternatives: Vec<String> = self
                .productions_of(NonterminalId::new(idx))
                .iter()
                .map(|&p| {
                    let rhs: Vec<String> = self
                        .production(p)
                        .rhs()
                        .iter()
                        .map(|&s| self.symbol_text(s))
                        .collect();
                    rhs.join(" ")
                })
                .collect();
            out.push_str(&format!("{} -> {}\n", data.name, alternatives.join(" | ")));
        }
        out
    }
}
