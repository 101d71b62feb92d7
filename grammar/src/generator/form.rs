//! Sentential forms as hash-consed stacks.
//!
//! A form is a symbol sequence read left to right; the generator only ever looks at and
//! replaces its *left* end, so a form is stored as a cons list `head :: tail` and every distinct
//! (head, tail) pair exists once. Equal forms therefore have equal [`FormId`]s, a form is a
//! `u32`, expansion shares the untouched tail, and "have I seen this form?" is an integer lookup.

use crate::ir::Symbol;
use rustc_hash::FxHashMap;

/// A sentential form in a [`FormArena`]. Meaningful only with the arena that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct FormId(u32);

impl FormId {
    /// The empty form (a finished sentence once its terminals are emitted).
    pub(crate) const EMPTY: FormId = FormId(0);
}

/// Owner of every form cell.
#[derive(Clone, Debug)]
pub(crate) struct FormArena {
    cells: Vec<(Symbol, FormId)>,
    index: FxHashMap<(Symbol, FormId), FormId>,
}

/// Bytes one cell costs: its slot plus its index entry (key, value and the table's control byte).
pub(crate) const CELL_BYTES: usize = 2 * std::mem::size_of::<(Symbol, FormId)>() + 8;

impl FormArena {
    pub(crate) fn new() -> FormArena {
        // Slot 0 stands for the empty form and is never read as a cell.
        let placeholder = (
            Symbol::Terminal(crate::ir::TerminalId::new(0)),
            FormId::EMPTY,
        );
        FormArena {
            cells: vec![placeholder],
            index: FxHashMap::default(),
        }
    }

    /// Number of distinct non-empty forms stored.
    pub(crate) fn len(&self) -> usize {
        self.cells.len() - 1
    }

    /// The form `head tail…`.
    pub(crate) fn cons(&mut self, head: Symbol, tail: FormId) -> FormId {
        if let Some(&id) = self.index.get(&(head, tail)) {
            return id;
        }
        let id = FormId(self.cells.len() as u32);
        self.cells.push((head, tail));
        self.index.insert((head, tail), id);
        id
    }

    /// The form `symbols… tail…`.
    pub(crate) fn push_all(&mut self, symbols: &[Symbol], tail: FormId) -> FormId {
        symbols
            .iter()
            .rev()
            .fold(tail, |form, &symbol| self.cons(symbol, form))
    }

    /// The leftmost symbol and the rest, or `None` for the empty form.
    pub(crate) fn split(&self, form: FormId) -> Option<(Symbol, FormId)> {
        if form == FormId::EMPTY {
            None
        } else {
            Some(self.cells[form.0 as usize])
        }
    }

    /// The form's symbols, left to right.
    pub(crate) fn symbols(&self, mut form: FormId) -> Vec<Symbol> {
        let mut out = Vec::new();
        while let Some((head, tail)) = self.split(form) {
            out.push(head);
            form = tail;
        }
        out
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::ir::{NonterminalId, TerminalId};

    #[test]
    fn equal_forms_share_one_id_and_read_back() {
        let mut arena = FormArena::new();
        let a = Symbol::Terminal(TerminalId::new(0));
        let b = Symbol::Nonterminal(NonterminalId::new(1));
        let x = arena.push_all(&[a, b, a], FormId::EMPTY);
        let tail = arena.push_all(&[a], FormId::EMPTY);
        let y = arena.push_all(&[a, b], tail);
        assert_eq!(x, y);
        assert_eq!(arena.symbols(x), vec![a, b, a]);
        assert_eq!(arena.len(), 3);
        assert_eq!(arena.split(FormId::EMPTY), None);
    }
}
