//! What an evaluation runs: seed ranges (`A..B`, both ends included) and letter lists.

use std::fmt;

use pushbench_harness::EpisodeKey;

/// An inclusive range of reset seeds: `0..199` is 200 seeds, `5` is one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeedRange {
    /// First seed.
    pub first: u64,
    /// Last seed (included).
    pub last: u64,
}

impl SeedRange {
    /// Parses `A..B` (both ends included) or a single seed `A`.
    pub fn parse(s: &str) -> Result<SeedRange, String> {
        let num = |v: &str| {
            v.trim()
                .parse::<u64>()
                .map_err(|_| format!("{s:?}: {v:?} is not a seed (a non-negative integer)"))
        };
        let range = match s.split_once("..") {
            Some((a, b)) => SeedRange {
                first: num(a)?,
                last: num(b.strip_prefix('=').unwrap_or(b))?,
            },
            None => {
                let n = num(s)?;
                SeedRange { first: n, last: n }
            }
        };
        if range.first > range.last {
            return Err(format!(
                "{s:?}: the first seed is after the last (ranges include both ends; did you mean {}..{}?)",
                range.last, range.first
            ));
        }
        Ok(range)
    }

    /// The seeds in order.
    pub fn iter(&self) -> impl Iterator<Item = u64> + use<> {
        self.first..=self.last
    }

    /// The first `n` seeds from 0: `0..n-1`.
    pub fn first_n(n: u64) -> Option<SeedRange> {
        SeedRange::starting_at(0, n)
    }

    /// `n` seeds from `first`: `first..first+n-1` (None if `n` is 0 or the end overflows).
    pub fn starting_at(first: u64, n: u64) -> Option<SeedRange> {
        let last = first.checked_add(n.checked_sub(1)?)?;
        Some(SeedRange { first, last })
    }
}

impl fmt::Display for SeedRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.first == self.last {
            write!(f, "{}", self.first)
        } else {
            write!(f, "{}..{}", self.first, self.last)
        }
    }
}

/// All 26 letters of Push-Alphabet.
pub fn all_letters() -> Vec<char> {
    ('A'..='Z').collect()
}

/// Parses `A,B,C` (or `all`) into sorted, de-duplicated capitals.
pub fn parse_letters(s: &str) -> Result<Vec<char>, String> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(all_letters());
    }
    let mut letters = Vec::new();
    for part in s.split(',') {
        let part = part.trim();
        let mut chars = part.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) if c.is_ascii_uppercase() => letters.push(c),
            _ => {
                return Err(format!(
                    "{part:?} is not a letter: --letters takes capitals A to Z, comma-separated (e.g. B,C,G) or `all`"
                ));
            }
        }
    }
    letters.sort_unstable();
    letters.dedup();
    Ok(letters)
}

/// A parsed `--letters` list (a newtype so clap takes it as one value, not many).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LetterList(pub Vec<char>);

impl LetterList {
    /// Parses `A,B,C` or `all` (see [`parse_letters`]).
    pub fn parse(s: &str) -> Result<LetterList, String> {
        parse_letters(s).map(LetterList)
    }
}

/// Every episode of a run, sorted by (letter, seed): Push-T when `letters` is None.
pub fn episodes(letters: Option<&[char]>, seeds: SeedRange) -> Vec<EpisodeKey> {
    let mut keys: Vec<EpisodeKey> = match letters {
        None => seeds
            .iter()
            .map(|seed| EpisodeKey { letter: None, seed })
            .collect(),
        Some(ls) => ls
            .iter()
            .flat_map(|&l| {
                seeds.iter().map(move |seed| EpisodeKey {
                    letter: Some(l),
                    seed,
                })
            })
            .collect(),
    };
    keys.sort_unstable();
    keys
}

impl SeedRange {
    /// The number of seeds.
    pub fn count(&self) -> u64 {
        self.last - self.first + 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_ranges_include_both_ends() {
        let r = SeedRange::parse("0..199").unwrap();
        assert_eq!(r.count(), 200);
        assert_eq!(r.iter().last(), Some(199));
        assert_eq!(r.to_string(), "0..199");
        let one = SeedRange::parse("5").unwrap();
        assert_eq!(
            (one.count(), one.first, one.to_string()),
            (1, 5, "5".to_string())
        );
        assert_eq!(SeedRange::parse("3..=4").unwrap().count(), 2);
        assert_eq!(SeedRange::parse("7..7").unwrap().count(), 1);
    }

    #[test]
    fn bad_seed_ranges_are_errors() {
        let e = SeedRange::parse("9..3").unwrap_err();
        assert!(e.contains("3..9"), "{e}");
        for bad in ["", "a..b", "-1..3", "1..", "..4", "1.5", "0..1..2"] {
            assert!(SeedRange::parse(bad).is_err(), "{bad:?}");
        }
        assert_eq!(SeedRange::first_n(0), None);
        assert_eq!(
            SeedRange::first_n(25),
            Some(SeedRange { first: 0, last: 24 })
        );
    }

    #[test]
    fn letters_parse_sorted_and_unique() {
        assert_eq!(parse_letters("C,B, B").unwrap(), vec!['B', 'C']);
        assert_eq!(parse_letters("all").unwrap().len(), 26);
        for bad in ["b", "AB", "", "A,,B", "1"] {
            assert!(parse_letters(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn episodes_sort_by_letter_then_seed() {
        let keys = episodes(Some(&['B', 'A']), SeedRange { first: 0, last: 1 });
        let got: Vec<_> = keys.iter().map(|k| (k.letter.unwrap(), k.seed)).collect();
        assert_eq!(got, vec![('A', 0), ('A', 1), ('B', 0), ('B', 1)]);
        assert_eq!(episodes(None, SeedRange { first: 3, last: 5 }).len(), 3);
    }
}
