//! What a function does to the lane's slots, as the rewriter walks it in program order:
//! the slots it reads before it has surely written them (`read_first`: the state it needs
//! on entry), the slots it surely writes on every path (`must_write`), the slots it may write
//! (`may_write`), and the state-buffer accesses left in it (static sites, every branch
//! counted once, callees counted per call).
//!
//! Blocks of `if`, `else`, `switch` and loops are walked as conditional: a write inside one
//! is a may-write only; a bare block (`{ … }` as a statement) is not. After a `return`, `continue` or `break` inside a block, later writes of
//! the enclosing blocks are may-writes too. Both are conservative: a slot wrongly taken for
//! carried state costs a load and a store, never a wrong value.

use std::collections::BTreeSet;

/// A function's effect on the slots (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct Summary {
    pub read_first: BTreeSet<u32>,
    pub must_write: BTreeSet<u32>,
    pub may_write: BTreeSet<u32>,
    /// State-buffer loads and stores (static sites).
    pub loads: u64,
    pub stores: u64,
    /// Of those, the sites whose slot is known only at run time (delay lines).
    pub dynamic: u64,
}

/// The walk of one function body: one frame per open block.
#[derive(Debug, Default)]
pub struct Walk {
    /// Per open block: its sure writes, whether an exit made later writes unsure, and
    /// whether it is bare (its sure writes are its parent's).
    frames: Vec<(BTreeSet<u32>, bool, bool)>,
    pub summary: Summary,
}

impl Walk {
    pub fn new() -> Self {
        Walk { frames: vec![(BTreeSet::new(), false, false)], summary: Summary::default() }
    }

    /// Opens a block: conditional (`if`, `else`, `switch`, a loop) or bare.
    pub fn open(&mut self, bare: bool) {
        self.frames.push((BTreeSet::new(), false, bare));
    }

    pub fn close(&mut self) {
        if self.frames.len() > 1 {
            let (sure, _, bare) = self.frames.pop().expect("a frame");
            if bare {
                self.frames.last_mut().expect("a frame").0.extend(sure);
            }
        }
    }

    /// A `return`, `continue` or `break`: inside a block, nothing after it is sure to run.
    pub fn exit(&mut self) {
        if self.frames.len() > 1 {
            for f in &mut self.frames {
                f.1 = true;
            }
        }
    }

    fn defined(&self, s: u32) -> bool {
        self.frames.iter().any(|f| f.0.contains(&s))
    }

    fn sure(&self) -> bool {
        !self.frames.iter().any(|f| f.1)
    }

    pub fn read(&mut self, s: u32) {
        if !self.defined(s) {
            self.summary.read_first.insert(s);
        }
    }

    pub fn write(&mut self, s: u32) {
        self.summary.may_write.insert(s);
        if self.sure() {
            self.frames.last_mut().expect("a frame").0.insert(s);
        }
    }

    /// A call of a function with summary `c`, after its arguments were read.
    pub fn call(&mut self, c: &Summary) {
        for &s in &c.read_first {
            self.read(s);
        }
        self.summary.may_write.extend(c.may_write.iter().copied());
        if self.sure() {
            self.frames.last_mut().expect("a frame").0.extend(c.must_write.iter().copied());
        }
        self.summary.loads += c.loads;
        self.summary.stores += c.stores;
        self.summary.dynamic += c.dynamic;
    }

    /// The summary of the whole body.
    pub fn finish(mut self) -> Summary {
        self.summary.must_write = self.frames.swap_remove(0).0;
        self.summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditional_writes_and_early_exits_are_not_sure() {
        let mut w = Walk::new();
        w.write(1);
        w.read(1);
        w.read(2);
        w.open(true);
        w.write(5);
        w.close();
        w.read(5);
        w.open(false);
        w.write(3);
        w.close();
        w.read(3);
        w.open(false);
        w.exit();
        w.close();
        w.write(4);
        w.read(4);
        let s = w.finish();
        assert_eq!(s.read_first.iter().copied().collect::<Vec<_>>(), vec![2, 3, 4]);
        assert_eq!(s.must_write.iter().copied().collect::<Vec<_>>(), vec![1, 5]);
        assert_eq!(s.may_write.iter().copied().collect::<Vec<_>>(), vec![1, 3, 4, 5]);
    }
}
