//! Summaries of trial results: mean, standard deviation, extremes and a
//! histogram. A histogram tells what a mean hides: many mediocre goals or a
//! few good ones (seed/thesis.txt §3.2, figures 3.3 and 3.4).

use serde::Serialize;

/// One histogram bin: `[lo, hi)` (the last one closed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bin {
    pub lo: f64,
    pub hi: f64,
    pub count: usize,
}

/// The summary of a set of values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n - 1); 0 for fewer than two values.
    pub sd: f64,
    pub min: f64,
    pub max: f64,
    pub histogram: Vec<Bin>,
}

impl Summary {
    /// Summarises the finite values among `values` into `bins` bins.
    pub fn of(values: &[f64], bins: usize) -> Summary {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Summary {
                n,
                mean: 0.0,
                sd: 0.0,
                min: 0.0,
                max: 0.0,
                histogram: Vec::new(),
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Summary {
            n,
            mean,
            sd,
            min,
            max,
            histogram: histogram(&v, min, max, bins.max(1)),
        }
    }

    /// The histogram as text, one bin a line, bars scaled to `width`.
    pub fn histogram_text(&self, width: usize) -> String {
        let top = self
            .histogram
            .iter()
            .map(|b| b.count)
            .max()
            .unwrap_or(0)
            .max(1);
        let mut s = String::new();
        for (i, b) in self.histogram.iter().enumerate() {
            let close = if i + 1 == self.histogram.len() {
                ']'
            } else {
                ')'
            };
            let bar = "#".repeat((b.count * width).div_ceil(top));
            s.push_str(&format!(
                "  [{:>8.3}, {:>8.3}{close} {:>5} {bar}\n",
                b.lo, b.hi, b.count
            ));
        }
        s
    }
}

fn histogram(v: &[f64], min: f64, max: f64, bins: usize) -> Vec<Bin> {
    if max <= min {
        return vec![Bin {
            lo: min,
            hi: max,
            count: v.len(),
        }];
    }
    let w = (max - min) / bins as f64;
    let mut out: Vec<Bin> = (0..bins)
        .map(|i| Bin {
            lo: min + w * i as f64,
            hi: if i + 1 == bins {
                max
            } else {
                min + w * (i + 1) as f64
            },
            count: 0,
        })
        .collect();
    for x in v {
        let k = (((x - min) / w) as usize).min(bins - 1);
        out[k].count += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mean_sd_extremes() {
        let s = Summary::of(&[1.0, 2.0, 3.0, 4.0, f64::NAN], 3);
        assert_eq!(s.n, 4);
        assert_relative_eq!(s.mean, 2.5);
        assert_relative_eq!(s.sd, (5.0f64 / 3.0).sqrt());
        assert_eq!((s.min, s.max), (1.0, 4.0));
        assert_eq!(s.histogram.iter().map(|b| b.count).sum::<usize>(), 4);
        assert_eq!(s.histogram.last().map(|b| b.count), Some(2)); // 3 and 4: [3, 4]
    }

    #[test]
    fn all_equal_values_make_one_bin() {
        let s = Summary::of(&[0.0; 5], 10);
        assert_eq!(s.histogram.len(), 1);
        assert_eq!(s.histogram[0].count, 5);
        assert_eq!(s.sd, 0.0);
        assert!(s.histogram_text(20).contains("#"));
    }

    #[test]
    fn empty_is_not_a_panic() {
        let s = Summary::of(&[], 10);
        assert_eq!(s.n, 0);
        assert!(s.histogram_text(20).is_empty());
    }

    #[test]
    fn bars_scale_to_the_tallest_bin() {
        let s = Summary::of(&[0.0, 0.0, 0.0, 0.0, 1.0], 2);
        let t = s.histogram_text(8);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[0].ends_with("########"), "{t}");
        assert!(lines[1].ends_with(" ##"), "{t}");
    }
}
