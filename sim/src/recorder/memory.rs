//! In-memory series: what metrics, plots and tests read.

use super::Recorder;
use crate::events::{Event, Level};
use std::collections::HashMap;

/// Keeps every scalar series (time stamps and values) and every event, in memory.
///
/// Series are stored in the order they first appear; a cursor predicts the next series from the
/// previous one (vehicles record the same series in the same order every output tick), so a
/// sample costs one string comparison instead of a map lookup.
#[derive(Debug, Default, Clone)]
pub struct MemoryRecorder {
    t_s: f64,
    names: Vec<String>,
    data: Vec<Series>,
    index: HashMap<String, usize>,
    cursor: usize,
    /// (time, path, text) of every event, in order.
    pub events: Vec<Event>,
}

#[derive(Debug, Default, Clone, PartialEq)]
pub struct Series {
    pub t_s: Vec<f64>,
    pub values: Vec<f64>,
}

impl Series {
    pub fn last(&self) -> Option<f64> {
        self.values.last().copied()
    }
    pub fn max(&self) -> Option<f64> {
        self.values.iter().copied().reduce(f64::max)
    }
    pub fn min(&self) -> Option<f64> {
        self.values.iter().copied().reduce(f64::min)
    }
    /// Mean of the samples with `t0 ≤ t < t1`.
    pub fn mean_between(&self, t0: f64, t1: f64) -> Option<f64> {
        let (mut sum, mut n) = (0.0, 0usize);
        for (t, v) in self.t_s.iter().zip(&self.values) {
            if *t >= t0 && *t < t1 {
                sum += v;
                n += 1;
            }
        }
        (n > 0).then(|| sum / n as f64)
    }
    pub fn max_between(&self, t0: f64, t1: f64) -> Option<f64> {
        self.t_s
            .iter()
            .zip(&self.values)
            .filter(|(t, _)| **t >= t0 && **t < t1)
            .map(|(_, v)| *v)
            .reduce(f64::max)
    }
    /// Value at time `t_s` by linear interpolation (clamped at the ends).
    pub fn at(&self, t_s: f64) -> Option<f64> {
        let i = self.t_s.partition_point(|t| *t < t_s);
        match (i, self.t_s.len()) {
            (_, 0) => None,
            (0, _) => self.values.first().copied(),
            (i, n) if i >= n => self.values.last().copied(),
            (i, _) => {
                let (t0, t1) = (self.t_s[i - 1], self.t_s[i]);
                let (v0, v1) = (self.values[i - 1], self.values[i]);
                Some(if t1 > t0 {
                    v0 + (v1 - v0) * (t_s - t0) / (t1 - t0)
                } else {
                    v1
                })
            }
        }
    }
}

impl MemoryRecorder {
    pub fn get(&self, path: &str) -> Option<&Series> {
        self.index.get(path).map(|i| &self.data[*i])
    }
    /// Series paths, sorted.
    pub fn paths(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.names.iter().map(String::as_str).collect();
        v.sort_unstable();
        v
    }
    /// (path, series) in sorted path order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Series)> {
        let mut order: Vec<usize> = (0..self.names.len()).collect();
        order.sort_by(|a, b| self.names[*a].cmp(&self.names[*b]));
        order
            .into_iter()
            .map(move |i| (self.names[i].as_str(), &self.data[i]))
    }
    pub fn len(&self) -> usize {
        self.names.len()
    }
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

impl Recorder for MemoryRecorder {
    fn wants_geometry(&self) -> bool {
        false
    }
    fn set_time(&mut self, t_s: f64) {
        self.t_s = t_s;
        self.cursor = 0;
    }
    fn scalar(&mut self, path: &str, value: f64) {
        let t = self.t_s;
        let i = if self.names.get(self.cursor).is_some_and(|n| n == path) {
            self.cursor
        } else if let Some(i) = self.index.get(path) {
            *i
        } else {
            self.names.push(path.to_owned());
            self.data.push(Series::default());
            self.index.insert(path.to_owned(), self.names.len() - 1);
            self.names.len() - 1
        };
        self.cursor = i + 1;
        let s = &mut self.data[i];
        s.t_s.push(t);
        s.values.push(value);
    }
    fn event(&mut self, path: &str, level: Level, text: &str) {
        self.events.push(Event {
            t_s: self.t_s,
            path: path.to_owned(),
            level,
            text: text.to_owned(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn series_are_kept_by_path_in_any_order() {
        let mut m = MemoryRecorder::default();
        for k in 0..3 {
            m.set_time(k as f64);
            m.scalar("b", k as f64);
            m.scalar("a", 10.0 * k as f64);
            if k == 1 {
                m.scalar("c", 5.0);
            }
        }
        m.set_time(3.0);
        m.scalar("a", 30.0);
        m.scalar("b", 3.0);
        assert_eq!(m.get("a").unwrap().values, vec![0.0, 10.0, 20.0, 30.0]);
        assert_eq!(m.get("b").unwrap().t_s, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(m.get("c").unwrap().values, vec![5.0]);
        assert_eq!(m.paths(), vec!["a", "b", "c"]);
        assert_eq!(m.get("a").unwrap().at(1.5), Some(15.0));
    }
}
