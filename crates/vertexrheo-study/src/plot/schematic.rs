//! Schematics of spring–dashpot models (the insets of the paper's
//! Fig. 2e-f and 6e-f): springs as zigzags, dashpots as a piston in a cup,
//! combined in series and in parallel, each element labelled, drawn with
//! the plot layer's lines and texts on a panel without axes.
//!
//! Layout, in data units: a spring or a dashpot is [`LEAF_WIDTH`] wide and
//! [`LEAF_HEIGHT`] high (its label above the symbol); elements in series
//! sit side by side, joined by wires; branches in parallel are stacked
//! [`BRANCH_GAP`] apart between two vertical rails; a branch narrower than
//! the widest is centred and wired to the rails. The load is applied at the
//! two ends of the horizontal leads.

use super::style::{Colour, Line, Marker, SeriesStyle};
use super::{Anchor, Panel, Scale, Series, TextLabel};

/// Width of a spring or a dashpot.
pub const LEAF_WIDTH: f64 = 2.0;
/// Height of a spring or a dashpot with its label.
pub const LEAF_HEIGHT: f64 = 1.0;
/// Vertical gap between parallel branches.
pub const BRANCH_GAP: f64 = 0.2;
/// Length of the wire from a rail to its branches, and of the leads.
const RAIL: f64 = 0.3;
/// Label font size (pixels at the default panel size).
const LABEL_SIZE: f64 = 22.0;

/// A spring–dashpot network.
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// A spring, with its label (`"E_1"`: `_` starts a subscript).
    Spring(String),
    /// A dashpot, with its label (`"η_1"`).
    Dashpot(String),
    /// Elements in series, left to right.
    Series(Vec<Element>),
    /// Branches in parallel, top to bottom.
    Parallel(Vec<Element>),
}

/// Lines and texts of a drawing in progress.
#[derive(Default)]
struct Drawing {
    lines: Vec<Vec<(f64, f64)>>,
    texts: Vec<TextLabel>,
}

impl Drawing {
    fn line(&mut self, pts: Vec<(f64, f64)>) {
        self.lines.push(pts);
    }

    fn wire(&mut self, x0: f64, x1: f64, y: f64) {
        if x1 > x0 {
            self.line(vec![(x0, y), (x1, y)]);
        }
    }

    fn label(&mut self, x: f64, y: f64, text: &str) {
        self.texts.push(TextLabel {
            at: (x, y),
            text: text.to_string(),
            size: LABEL_SIZE,
            anchor: Anchor::Below,
        });
    }
}

impl Element {
    /// Natural `(width, height)`.
    fn size(&self) -> (f64, f64) {
        match self {
            Element::Spring(_) | Element::Dashpot(_) => (LEAF_WIDTH, LEAF_HEIGHT),
            Element::Series(v) => v
                .iter()
                .map(Element::size)
                .fold((0.0, 0.0), |a, s| (a.0 + s.0, a.1.max(s.1))),
            Element::Parallel(v) => {
                let w = v.iter().map(|e| e.size().0).fold(0.0, f64::max);
                let h: f64 = v.iter().map(|e| e.size().1).sum();
                let gaps = BRANCH_GAP * v.len().saturating_sub(1) as f64;
                (w + 2.0 * RAIL, h + gaps)
            }
        }
    }

    /// Draw into the slot from `x0` to `x1` (at least the natural width) on
    /// the centre line `y`: centred, wired to both ends.
    fn draw(&self, x0: f64, x1: f64, y: f64, d: &mut Drawing) {
        let (w, h) = self.size();
        let a = 0.5 * (x0 + x1 - w);
        let b = a + w;
        d.wire(x0, a, y);
        d.wire(b, x1, y);
        match self {
            Element::Spring(label) => {
                // lead, six zigzag strokes, lead
                let (lead, amp, n) = (0.4, 0.2, 6);
                let step = (w - 2.0 * lead) / n as f64;
                let mut pts = vec![(a, y), (a + lead, y)];
                for i in 0..n {
                    let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                    pts.push((a + lead + (i as f64 + 0.5) * step, y + sign * amp));
                }
                pts.push((b - lead, y));
                pts.push((b, y));
                d.line(pts);
                d.label(0.5 * (a + b), y + amp + 0.1, label);
            }
            Element::Dashpot(label) => {
                // rod and piston, cup open to the left, lead
                let (piston, cup0, cup1, half) = (a + 0.8, a + 0.5, a + 1.5, 0.25);
                d.wire(a, piston, y);
                d.line(vec![(piston, y - 0.7 * half), (piston, y + 0.7 * half)]);
                d.line(vec![
                    (cup0, y + half),
                    (cup1, y + half),
                    (cup1, y - half),
                    (cup0, y - half),
                ]);
                d.wire(cup1, b, y);
                d.label(0.5 * (cup0 + cup1), y + half + 0.05, label);
            }
            Element::Series(v) => {
                let mut x = a;
                for e in v {
                    let ew = e.size().0;
                    e.draw(x, x + ew, y, d);
                    x += ew;
                }
            }
            Element::Parallel(v) => {
                let (r0, r1) = (a + RAIL, b - RAIL);
                d.wire(a, r0, y);
                d.wire(r1, b, y);
                let mut top = y + 0.5 * h;
                let mut centres = Vec::with_capacity(v.len());
                for e in v {
                    let eh = e.size().1;
                    let c = top - 0.5 * eh;
                    e.draw(r0, r1, c, d);
                    centres.push(c);
                    top -= eh + BRANCH_GAP;
                }
                if let (Some(&hi), Some(&lo)) = (centres.first(), centres.last()) {
                    if hi > lo {
                        d.line(vec![(r0, hi), (r0, lo)]);
                        d.line(vec![(r1, hi), (r1, lo)]);
                    }
                }
            }
        }
    }
}

/// A panel without axes showing the network `e` in black, its labels above
/// each element, with a lead at each end, scaled to fill the panel with
/// equal units on both axes. Empty series or parallel groups draw wires
/// only.
pub fn schematic_panel(e: &Element) -> Panel {
    let (w, h) = e.size();
    let total = w + 2.0 * RAIL;
    let mut d = Drawing::default();
    e.draw(0.0, total, 0.0, &mut d);
    let style = SeriesStyle {
        colour: Colour::BLACK,
        line: Line::Solid,
        marker: Marker::None,
    };
    let mut panel = Panel::new("", "", "");
    panel.x_scale = Scale::Linear;
    panel.y_scale = Scale::Linear;
    panel.series = d
        .lines
        .into_iter()
        .map(|pts| {
            let (x, y) = pts.into_iter().unzip();
            Series::new("", x, y, style)
        })
        .collect();
    panel.texts = d.texts;
    panel.legend = false;
    panel.axes = false;
    panel.equal_aspect = true;
    let m = 0.1;
    panel.x_range = Some((-m, total + m));
    panel.y_range = Some((-0.5 * h - m, 0.5 * h + m));
    panel
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sls() -> Element {
        Element::Parallel(vec![
            Element::Spring("E_2".into()),
            Element::Series(vec![
                Element::Spring("E_1".into()),
                Element::Dashpot("η_1".into()),
            ]),
        ])
    }

    #[test]
    fn sls_schematic_has_its_labels_and_stays_inside_its_range() {
        let p = schematic_panel(&sls());
        let mut labels: Vec<&str> = p.texts.iter().map(|t| t.text.as_str()).collect();
        labels.sort_unstable();
        assert_eq!(labels, vec!["E_1", "E_2", "η_1"]);
        assert!(!p.axes && !p.legend && p.equal_aspect);
        let (x0, x1) = p.x_range.unwrap();
        let (y0, y1) = p.y_range.unwrap();
        for s in &p.series {
            assert!(s.x.iter().all(|&x| x >= x0 && x <= x1));
            assert!(s.y.iter().all(|&y| y >= y0 && y <= y1));
        }
        for t in &p.texts {
            assert!(t.at.0 > x0 && t.at.0 < x1 && t.at.1 > y0 && t.at.1 < y1);
        }
        // two branches: the spring on top, the Maxwell element below
        let e2 = p.texts.iter().find(|t| t.text == "E_2").unwrap();
        let e1 = p.texts.iter().find(|t| t.text == "E_1").unwrap();
        assert!(e2.at.1 > e1.at.1);
        assert_eq!(sls().size(), (2.0 * LEAF_WIDTH + 0.6, 2.0 + BRANCH_GAP));
    }

    #[test]
    fn a_single_spring_and_empty_groups_do_not_fail() {
        let p = schematic_panel(&Element::Spring("E".into()));
        assert_eq!(p.texts.len(), 1);
        // the zigzag and the two outer leads
        assert_eq!(p.series.len(), 3);
        let empty = schematic_panel(&Element::Parallel(Vec::new()));
        assert!(empty.texts.is_empty());
        let empty = schematic_panel(&Element::Series(Vec::new()));
        assert!(empty.texts.is_empty());
    }
}
