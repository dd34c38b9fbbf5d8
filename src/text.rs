//! Names formed at compile time: the rows the output table and the event indicators repeat for
//! every probe and section slot (`probe[0].depth`, `indicator_arrival_3`) are written once, per
//! quantity, and formed for each slot of [`crate::field::stations::PROBES`] and
//! [`crate::field::stations::SECTIONS`] into static memory, so that the tables stay `'static`
//! slices of `&'static str` names (the FMU's variables, the node's wire, Python's columns).

/// A text of at most `N` bytes, formed in a `const` context.
#[derive(Debug, Clone, Copy)]
pub struct Text<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> Text<N> {
    pub const EMPTY: Self = Text { bytes: [0; N], len: 0 };

    /// `parts` joined, each a piece of text or a number (a slot).
    pub const fn join(parts: &[Part]) -> Self {
        let mut t = Self::EMPTY;
        let mut i = 0;
        while i < parts.len() {
            t = match parts[i] {
                Part::Str(s) => t.push(s.as_bytes()),
                Part::Num(n) => t.push_num(n),
            };
            i += 1;
        }
        t
    }

    const fn push(mut self, s: &[u8]) -> Self {
        let mut i = 0;
        while i < s.len() {
            assert!(self.len < N, "a formed name is longer than its buffer");
            self.bytes[self.len] = s[i];
            self.len += 1;
            i += 1;
        }
        self
    }

    const fn push_num(self, n: usize) -> Self {
        let mut digits = [0u8; 20];
        let (mut d, mut n) = (digits.len(), n);
        loop {
            d -= 1;
            digits[d] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        self.push(digits.split_at(d).1)
    }

    /// The text (held in a `static`, so it lives as long as the program).
    pub const fn as_str(&'static self) -> &'static str {
        match std::str::from_utf8(self.bytes.split_at(self.len).0) {
            Ok(s) => s,
            Err(_) => panic!("a formed name is text"),
        }
    }
}

/// A piece of a formed text.
#[derive(Debug, Clone, Copy)]
pub enum Part {
    Str(&'static str),
    Num(usize),
}

#[cfg(test)]
mod tests {
    use super::*;

    static T: Text<16> = Text::join(&[Part::Str("probe_"), Part::Num(12), Part::Str("_x")]);
    static Z: Text<4> = Text::join(&[Part::Num(0)]);

    #[test]
    fn parts_are_joined_with_numbers_in_decimal() {
        assert_eq!(T.as_str(), "probe_12_x");
        assert_eq!(Z.as_str(), "0");
    }
}
