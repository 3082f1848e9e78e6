//! Cell colours by number of neighbours, as in the paper's Fig. 1:
//! 4 white, 5 red, 6 grey, 7 blue, 8 yellow. Not in the paper (documented
//! choice): 3 or fewer green ([`OTHER_LOW`]), 9 or more purple
//! ([`OTHER_HIGH`]).

/// Colour of cells with 3 or fewer neighbours (green).
pub const OTHER_LOW: [u8; 3] = [60, 180, 75];
/// Colour of cells with 9 or more neighbours (purple).
pub const OTHER_HIGH: [u8; 3] = [145, 30, 180];

/// sRGB colour of a cell with `n` neighbours.
pub fn neighbour_colour(n: usize) -> [u8; 3] {
    match n {
        0..=3 => OTHER_LOW,
        4 => [255, 255, 255],
        5 => [228, 26, 28],
        6 => [180, 180, 180],
        7 => [55, 100, 200],
        8 => [255, 220, 40],
        _ => OTHER_HIGH,
    }
}

/// `#rrggbb`.
pub fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_colours() {
        assert_eq!(hex(neighbour_colour(4)), "#ffffff");
        assert_eq!(neighbour_colour(3), OTHER_LOW);
        assert_eq!(neighbour_colour(9), OTHER_HIGH);
        let all: std::collections::HashSet<_> = (3..=9).map(neighbour_colour).collect();
        assert_eq!(all.len(), 7);
    }
}
