//! The parse tree: exactly what was written, with spans, before any name is resolved.

use crate::source::Span;

/// A name as written, with where it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where.
    pub span: Span,
}

/// One symbol on a right-hand side.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymbolAst {
    /// A bare name.
    Nonterminal(Ident),
    /// A quoted string; `name` is without the quotes.
    Terminal(Ident),
}

impl SymbolAst {
    /// The name (without quotes) and span.
    pub fn ident(&self) -> &Ident {
        match self {
            SymbolAst::Nonterminal(ident) | SymbolAst::Terminal(ident) => ident,
        }
    }
}

/// One alternative of a production line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Alternative {
    /// The symbols, left to right; empty for ε.
    pub symbols: Vec<SymbolAst>,
    /// From the first symbol to the last; empty (zero width) where an ε alternative stands.
    pub span: Span,
}

/// A production line `A -> α | β | …`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProductionLine {
    /// The left-hand side.
    pub lhs: Ident,
    /// Its alternatives, at least one.
    pub alternatives: Vec<Alternative>,
}

/// One meaningful line of a grammar file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Item {
    /// `%start S`.
    Start(Ident),
    /// `%commands A B …`, with the span of the whole directive.
    Commands(Vec<Ident>, Span),
    /// `A -> …`.
    Production(ProductionLine),
}

/// A whole file: its items in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GrammarFile {
    /// Items, in the order written.
    pub items: Vec<Item>,
}
