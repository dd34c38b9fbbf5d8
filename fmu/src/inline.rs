//! Short strings held inline, for the names the variable table forms (`der(g)`, `1/s`).
//!
//! **No process-wide heap.** Every table the library builds once (the variables, the tokens, the
//! settings' index) lives in its own static memory, never on the heap: a host that loads the
//! library, uses it and unloads it again (`dlopen` … `dlclose`, once per run of a parameter
//! study) gets all of it back with the library's pages. A table on the heap would stay
//! allocated after the unload, on every load again (tests/c/reload.c measures it).

/// A string of at most `N` bytes, held inline.
#[derive(Debug, Clone, Copy)]
pub struct InlineStr<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> InlineStr<N> {
    /// `s`, or `None` when it is longer than `N` bytes.
    pub fn new(s: &str) -> Option<Self> {
        let mut bytes = [0; N];
        bytes.get_mut(..s.len())?.copy_from_slice(s.as_bytes());
        Some(InlineStr { bytes, len: s.len() })
    }

    pub fn as_str(&self) -> &str {
        // The bytes are a whole `str` copied in `new`.
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_what_fits_and_refuses_the_rest() {
        assert_eq!(InlineStr::<8>::new("der(g)").unwrap().as_str(), "der(g)");
        assert_eq!(InlineStr::<6>::new("der(g)").unwrap().as_str(), "der(g)");
        assert!(InlineStr::<5>::new("der(g)").is_none());
        assert_eq!(InlineStr::<4>::new("").unwrap().as_str(), "");
    }
}
