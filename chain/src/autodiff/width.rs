//! The one dispatch from a number of derivative directions to [`Jet`](super::Jet) widths: passes of the
//! narrowest width that holds the directions left, each width's scratch built on first use and reused.
//!
//! The widths step by 4 up to 24, then by 2 to 36, then by 4 to 40: a pass costs about its width plus a
//! fixed part (the values, which every pass computes again), so the steps bound the wasted directions,
//! the widest pass holds a multi-link arm's states and inputs with its twist modes in one pass, and the
//! set is small enough to compile once per width. Each direction of a
//! jet is computed by the same operations whatever the width, so the split changes no result.

/// The widths a pass may take, ascending.
const WIDTHS: [usize; 12] = [4, 8, 12, 16, 20, 24, 26, 28, 30, 32, 34, 36];
/// The widest pass.
const WIDEST: usize = 40;

/// The width of the pass that starts with `left` directions to go.
pub(crate) fn width(left: usize) -> usize {
    WIDTHS.into_iter().find(|&w| left <= w).unwrap_or(WIDEST)
}

/// A scratch type for each jet width N (a type constructor).
pub(crate) trait Family {
    /// The scratch of a pass of width N.
    type At<const N: usize>;
}

/// One kind of jet pass: builds its scratch at a width and runs the pass seeded with the directions
/// `start .. start + N` (fewer in the last pass).
pub(crate) trait Pass<F: Family> {
    /// The scratch of width N.
    fn build<const N: usize>(&mut self) -> F::At<N>;
    /// The pass over the directions from `start`.
    fn run<const N: usize>(&mut self, scratch: &mut F::At<N>, start: usize);
}

/// The scratch of every width, each built on first use.
pub(crate) struct ByWidth<F: Family> {
    w4: Option<F::At<4>>,
    w8: Option<F::At<8>>,
    w12: Option<F::At<12>>,
    w16: Option<F::At<16>>,
    w20: Option<F::At<20>>,
    w24: Option<F::At<24>>,
    w26: Option<F::At<26>>,
    w28: Option<F::At<28>>,
    w30: Option<F::At<30>>,
    w32: Option<F::At<32>>,
    w34: Option<F::At<34>>,
    w36: Option<F::At<36>>,
    w40: Option<F::At<40>>,
}

impl<F: Family> Default for ByWidth<F> {
    fn default() -> Self {
        Self {
            w4: None,
            w8: None,
            w12: None,
            w16: None,
            w20: None,
            w24: None,
            w26: None,
            w28: None,
            w30: None,
            w32: None,
            w34: None,
            w36: None,
            w40: None,
        }
    }
}

impl<F: Family> ByWidth<F> {
    /// Runs `pass` over `directions` directions in passes of [`width`], in ascending order of `start`.
    pub(crate) fn run(&mut self, directions: usize, pass: &mut impl Pass<F>) {
        let mut start = 0;
        while start < directions {
            let w = width(directions - start);
            macro_rules! at {
                ($field:ident) => {{
                    let s = self.$field.get_or_insert_with(|| pass.build());
                    pass.run(s, start);
                }};
            }
            match w {
                4 => at!(w4),
                8 => at!(w8),
                12 => at!(w12),
                16 => at!(w16),
                20 => at!(w20),
                24 => at!(w24),
                26 => at!(w26),
                28 => at!(w28),
                30 => at!(w30),
                32 => at!(w32),
                34 => at!(w34),
                36 => at!(w36),
                _ => at!(w40),
            }
            start += w;
        }
    }

    /// Builds the scratch of every pass that [`ByWidth::run`] will take for `directions`, ahead of the
    /// hot path.
    pub(crate) fn prepare(&mut self, directions: usize, pass: &mut impl Pass<F>) {
        self.run(directions, &mut BuildOnly(pass));
    }
}

/// A pass that only builds its scratch.
struct BuildOnly<'p, P>(&'p mut P);

impl<F: Family, P: Pass<F>> Pass<F> for BuildOnly<'_, P> {
    fn build<const N: usize>(&mut self) -> F::At<N> {
        self.0.build()
    }
    fn run<const N: usize>(&mut self, _: &mut F::At<N>, _: usize) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Sizes;
    impl Family for Sizes {
        type At<const N: usize> = usize;
    }
    struct Record(Vec<(usize, usize)>);
    impl Pass<Sizes> for Record {
        fn build<const N: usize>(&mut self) -> usize {
            N
        }
        fn run<const N: usize>(&mut self, scratch: &mut usize, start: usize) {
            self.0.push((*scratch, start));
        }
    }

    /// Passes of 40 while more than 40 directions are left, then the narrowest width that holds the rest:
    /// 35 in one pass of 36, 39 in one of 40, 65 = 40 + 26 (25 left), 69 = 40 + 30 (29 left),
    /// 90 = 40 + 40 + 12 (10 left).
    #[test]
    fn passes_cover_the_directions() {
        for (directions, passes) in [
            (35, vec![(36, 0)]),
            (39, vec![(40, 0)]),
            (65, vec![(40, 0), (26, 40)]),
            (69, vec![(40, 0), (30, 40)]),
            (90, vec![(40, 0), (40, 40), (12, 80)]),
        ] {
            let mut widths = ByWidth::<Sizes>::default();
            let mut r = Record(Vec::new());
            widths.run(directions, &mut r);
            assert_eq!(r.0, passes, "{directions} directions");
        }
        assert_eq!(width(0), 4);
        assert_eq!(width(25), 26);
        assert_eq!(width(33), 34);
        assert_eq!(width(35), 36);
        assert_eq!(width(41), 40);
    }
}
