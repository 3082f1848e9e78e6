//! Colours, line and marker styles of a plotted series.

/// An opaque sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Colour {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

/// The default palette of data series: the Okabe–Ito colour-blind-safe
/// colours without black, ordered so that the first few are the most
/// distinct on white, then four of Tol's muted colours: eleven distinct
/// colours, enough for ten seeds without repeating. Black and grey are not
/// in it: they are the colours of legend keys and of reference lines
/// ([`SeriesStyle::reference`]), so that a palette colour always means one
/// data series.
pub const PALETTE: [Colour; 11] = [
    Colour::rgb(0x00, 0x72, 0xB2), // blue
    Colour::rgb(0xD5, 0x5E, 0x00), // vermillion
    Colour::rgb(0x00, 0x9E, 0x73), // bluish green
    Colour::rgb(0xE6, 0x9F, 0x00), // orange
    Colour::rgb(0xCC, 0x79, 0xA7), // reddish purple
    Colour::rgb(0x56, 0xB4, 0xE9), // sky blue
    Colour::rgb(0x88, 0x22, 0x55), // wine
    Colour::rgb(0xC8, 0xB4, 0x00), // darkened yellow (pure F0E442 is unreadable on white)
    Colour::rgb(0x33, 0x22, 0x88), // indigo
    Colour::rgb(0x44, 0xAA, 0x99), // teal
    Colour::rgb(0x99, 0x99, 0x33), // olive
];

/// Colours of reference lines (closed forms, theory): black and a mid grey,
/// neither of which is in [`PALETTE`].
pub const REFERENCE_COLOURS: [Colour; 2] = [Colour::BLACK, Colour::rgb(0x80, 0x80, 0x80)];

/// Line patterns of reference lines, in the order [`SeriesStyle::reference`]
/// uses them.
const REFERENCE_LINES: [Line; 3] = [Line::Dashed, Line::Dotted, Line::DashDot];

impl Colour {
    /// Black.
    pub const BLACK: Colour = Colour::rgb(0, 0, 0);
    /// Mid grey, e.g. for reference curves.
    pub const GREY: Colour = Colour::rgb(0x80, 0x80, 0x80);

    /// A colour from its red, green and blue components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }

    /// Entry `index` of the default [`PALETTE`], cycling past its end.
    pub fn palette(index: usize) -> Self {
        PALETTE[index % PALETTE.len()]
    }

    pub(crate) fn rgb_color(self) -> plotters::style::RGBColor {
        plotters::style::RGBColor(self.r, self.g, self.b)
    }
}

/// How the points of a series are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Line {
    /// A solid line.
    Solid,
    /// A dashed line (the convention for fits and theory curves).
    Dashed,
    /// A dotted line.
    Dotted,
    /// Alternating dashes and dots.
    DashDot,
    /// No line: markers only.
    None,
}

/// The symbol drawn at every data point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Marker {
    /// No marker: line only.
    None,
    /// A filled circle.
    Circle,
    /// An open (hollow) circle.
    OpenCircle,
    /// A filled square.
    Square,
    /// A filled upward triangle.
    Triangle,
    /// An open (hollow) square.
    OpenSquare,
    /// An open (hollow) upward triangle.
    OpenTriangle,
}

impl Marker {
    /// The open (hollow) marker of the same shape (itself if open or none).
    pub fn open(self) -> Marker {
        match self {
            Marker::Circle => Marker::OpenCircle,
            Marker::Square => Marker::OpenSquare,
            Marker::Triangle => Marker::OpenTriangle,
            m => m,
        }
    }
}

/// Colour, line and marker of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SeriesStyle {
    /// Colour of line, markers and error bars.
    pub colour: Colour,
    /// How points are joined.
    pub line: Line,
    /// Symbol at each point.
    pub marker: Marker,
}

impl SeriesStyle {
    /// Solid line, no markers, in palette colour `index`.
    pub fn line(index: usize) -> Self {
        Self {
            colour: Colour::palette(index),
            line: Line::Solid,
            marker: Marker::None,
        }
    }

    /// Markers only, in palette colour `index`.
    pub fn markers(index: usize, marker: Marker) -> Self {
        Self {
            colour: Colour::palette(index),
            line: Line::None,
            marker,
        }
    }

    /// Solid line with markers, in palette colour `index`.
    pub fn line_markers(index: usize, marker: Marker) -> Self {
        Self {
            colour: Colour::palette(index),
            line: Line::Solid,
            marker,
        }
    }

    /// Dashed line without markers (fits, theory), in palette colour `index`.
    pub fn dashed(index: usize) -> Self {
        Self {
            colour: Colour::palette(index),
            line: Line::Dashed,
            marker: Marker::None,
        }
    }

    /// Reference line `index` (a closed form, a theory curve): black, then
    /// grey, each dashed, dotted and dash-dotted, without markers. These
    /// colours are not in [`PALETTE`], so a reference line never shares its
    /// colour with a data series; six distinct styles, then they repeat.
    pub fn reference(index: usize) -> Self {
        let i = index % (REFERENCE_LINES.len() * REFERENCE_COLOURS.len());
        Self {
            colour: REFERENCE_COLOURS[i / REFERENCE_LINES.len()],
            line: REFERENCE_LINES[i % REFERENCE_LINES.len()],
            marker: Marker::None,
        }
    }

    /// The same style in another colour.
    pub fn with_colour(mut self, colour: Colour) -> Self {
        self.colour = colour;
        self
    }
}

#[cfg(test)]
mod palette_tests {
    use super::*;

    #[test]
    fn palette_has_ten_distinct_colours_and_no_reference_colour() {
        for (i, c) in PALETTE.iter().enumerate() {
            assert!(
                !REFERENCE_COLOURS.contains(c),
                "colour {i} is a reference colour"
            );
            assert!(!PALETTE[..i].contains(c), "colour {i} repeats");
            // not a grey: a palette colour is never mistaken for a reference line
            assert!(c.r != c.g || c.g != c.b, "colour {i} is a grey");
        }
        assert!(PALETTE.len() >= 10);
    }

    #[test]
    fn reference_styles_are_distinct_and_never_palette_colours() {
        let n = REFERENCE_LINES.len() * REFERENCE_COLOURS.len();
        let styles: Vec<SeriesStyle> = (0..n).map(SeriesStyle::reference).collect();
        for (i, s) in styles.iter().enumerate() {
            assert!(!PALETTE.contains(&s.colour));
            assert_ne!(s.line, Line::Solid);
            assert!(!styles[..i].contains(s), "reference style {i} repeats");
        }
        assert_eq!(SeriesStyle::reference(n), styles[0]);
    }
}
