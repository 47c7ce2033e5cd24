//! Readers for LAMMPS and LIGGGHTS text dump files (`dump custom` / `dump
//! atom` style frames), so that a host simulation can be analysed after the
//! fact.
//!
//! A frame must give `id`, `x` and `y` (or unwrapped `xu yu`, or scaled
//! `xs ys` / `xsu ysu`) and either `radius` or `diameter`; `vx`, `vy` and a
//! spin about z (`omegaz`, or LIGGGHTS' `omega[3]`) are used when present.
//! The box is orthogonal (`ITEM: BOX BOUNDS` with two numbers per line) or
//! triclinic with an `xy` tilt only (`ITEM: BOX BOUNDS xy xz yz`, three
//! numbers per line, `xz = yz = 0`: a sheared 2-D box); `pp` in the first
//! two directions makes it periodic. The z
//! coordinate is ignored (a monolayer or a `dimension 2` run). A column of
//! rotation angles about z (radians, counter-clockwise, accumulated over
//! the run: `theta`, `f_rot`, `f_rot[3]`, or one named by the caller) gives
//! the rotations between two frames. `ITEM: UNITS`
//! and `ITEM: TIME` lines before a frame's timestep are read and skipped
//! (the time is kept).
//!
//! The reader trusts nothing it reads: memory grows with the rows actually
//! present (a declared atom count only bounds them), every value must be a
//! finite number, atom ids must be distinct within a frame, and every
//! refusal names the line and the field (the caller adds the file).

use dem2d::geom::{Mat2, Real, Vec2};
use std::collections::HashMap;

/// One frame, rows in the file's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The timestep of the frame.
    pub timestep: u64,
    /// The simulation time (`ITEM: TIME`), when dumped.
    pub time: Option<Real>,
    /// The line of the frame's `ITEM: TIMESTEP` (1-based).
    pub line: usize,
    /// Box lower corner (x, y).
    pub lo: Vec2,
    /// Box upper corner (x, y) of the untilted box: `lo + (lx, ly)`.
    pub hi: Vec2,
    /// The `xy` tilt of a triclinic box (0 for an orthogonal one).
    pub tilt: Real,
    /// Periodic in x and in y.
    pub periodic: [bool; 2],
    /// Atom ids (distinct).
    pub id: Vec<u64>,
    /// Positions, as dumped (scaled coordinates converted to box units).
    pub x: Vec<Vec2>,
    /// Radii (half the `diameter` column when that is what was dumped).
    pub radius: Vec<Real>,
    /// Velocities, when dumped.
    pub v: Option<Vec<Vec2>>,
    /// Spins about z, when dumped.
    pub omega: Option<Vec<Real>>,
    /// Rotation angles about z (radians), when dumped.
    pub angle: Option<Vec<Real>>,
}

impl Frame {
    /// The cell matrix of the box (columns: the box vectors `(lx, 0)` and
    /// `(xy, ly)`).
    pub fn h(&self) -> Mat2 {
        Mat2::new(self.hi.x - self.lo.x, self.tilt, 0.0, self.hi.y - self.lo.y)
    }
}

/// Lines with their 1-based numbers, one look-ahead.
struct Lines<'a> {
    it: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>,
    /// Number of the last line of the text (for "ends after line" errors).
    last: usize,
}

impl<'a> Lines<'a> {
    fn next(&mut self) -> Option<(usize, &'a str)> {
        let (k, l) = self.it.next()?;
        self.last = k + 1;
        Some((k + 1, l))
    }
    fn peek(&mut self) -> Option<&'a str> {
        self.it.peek().map(|(_, l)| *l)
    }
    /// The next line, which must exist: `what` says what was expected.
    fn need(&mut self, what: &str) -> Result<(usize, &'a str), String> {
        let after = self.last;
        self.next().ok_or_else(|| {
            format!(
                "line {}: the file ends where {what} was expected",
                after + 1
            )
        })
    }
}

/// Shortens a token for an error message.
fn shown(s: &str) -> String {
    let t: String = s.chars().take(40).collect();
    if t.len() < s.len() {
        format!("'{t}...'")
    } else {
        format!("'{t}'")
    }
}

/// A finite number from `tok`, or an error naming the line and field.
fn real(tok: Option<&str>, field: &str, ln: usize) -> Result<Real, String> {
    let t = tok.ok_or_else(|| format!("line {ln}, {field}: missing"))?;
    let v: Real = t
        .parse()
        .map_err(|_| format!("line {ln}, {field}: {} is not a number", shown(t)))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("line {ln}, {field}: {} is not finite", shown(t)))
    }
}

/// A non-negative integer from `tok`.
fn count(tok: Option<&str>, field: &str, ln: usize) -> Result<u64, String> {
    let t = tok.ok_or_else(|| format!("line {ln}, {field}: missing"))?;
    t.parse().map_err(|_| {
        format!(
            "line {ln}, {field}: {} is not a non-negative integer",
            shown(t)
        )
    })
}

/// Which columns of `ITEM: ATOMS` hold what.
struct Columns {
    n: usize,
    id: usize,
    x: usize,
    y: usize,
    scaled: bool,
    r: usize,
    diameter: bool,
    v: Option<(usize, usize)>,
    w: Option<usize>,
    angle: Option<usize>,
    names: Vec<String>,
}

impl Columns {
    fn parse(header: &str, ln: usize, angle: Option<&str>) -> Result<Columns, String> {
        let names: Vec<String> = header.split_whitespace().map(String::from).collect();
        let col = |name: &str| names.iter().position(|c| c == name);
        let at = format!("line {ln} (ITEM: ATOMS)");
        for (i, c) in names.iter().enumerate() {
            if names[..i].contains(c) {
                return Err(format!("{at}: column '{c}' is named twice"));
            }
        }
        let id = col("id").ok_or(format!("{at}: no 'id' column"))?;
        let pick = |pairs: &[(&str, &str, bool)]| {
            pairs
                .iter()
                .find_map(|(a, b, s)| Some((col(a)?, col(b)?, *s)))
        };
        let (x, y, scaled) = pick(&[
            ("x", "y", false),
            ("xu", "yu", false),
            ("xs", "ys", true),
            ("xsu", "ysu", true),
        ])
        .ok_or(format!(
            "{at}: no position columns ('x y', 'xu yu', 'xs ys' or 'xsu ysu')"
        ))?;
        let (r, diameter) = match (col("radius"), col("diameter")) {
            (Some(c), _) => (c, false),
            (_, Some(c)) => (c, true),
            _ => return Err(format!("{at}: no 'radius' or 'diameter' column")),
        };
        Ok(Columns {
            n: names.len(),
            id,
            x,
            y,
            scaled,
            r,
            diameter,
            v: col("vx").zip(col("vy")),
            w: col("omegaz").or(col("omega[3]")),
            angle: match angle {
                Some(a) => Some(col(a).ok_or(format!("{at}: no rotation column '{a}'"))?),
                None => ["theta", "f_rot", "f_rot[3]"].iter().find_map(|c| col(c)),
            },
            names,
        })
    }
}

/// Parses every frame of a dump file's text.
#[cfg(test)]
pub fn parse(text: &str) -> Result<Vec<Frame>, String> {
    parse_with(text, None)
}

/// Parses every frame of a dump file's text, the rotation angles from the
/// column `angle` (else from `theta`, `f_rot` or `f_rot[3]` when present).
pub fn parse_with(text: &str, angle: Option<&str>) -> Result<Vec<Frame>, String> {
    let mut lines = Lines {
        it: text.lines().enumerate().peekable(),
        last: 0,
    };
    let mut frames = Vec::new();
    while let Some(l) = lines.peek() {
        if l.trim().is_empty() {
            lines.next();
            continue;
        }
        frames.push(frame(&mut lines, angle)?);
    }
    if frames.is_empty() {
        return Err("no frames in the dump (no 'ITEM: TIMESTEP' line)".into());
    }
    Ok(frames)
}

/// One frame, from its first line (`ITEM: UNITS`, `ITEM: TIME` or `ITEM:
/// TIMESTEP`) to its last atom row.
fn frame(lines: &mut Lines, angle: Option<&str>) -> Result<Frame, String> {
    let mut time = None;
    let (start, timestep) = loop {
        let (ln, l) = lines.need("'ITEM: TIMESTEP'")?;
        let l = l.trim_end();
        if l == "ITEM: UNITS" {
            lines.need("the units")?;
        } else if l == "ITEM: TIME" {
            let (vl, v) = lines.need("the time")?;
            time = Some(real(v.split_whitespace().next(), "time", vl)?);
        } else if l == "ITEM: TIMESTEP" {
            let (vl, v) = lines.need("the timestep")?;
            break (ln, count(v.split_whitespace().next(), "timestep", vl)?);
        } else {
            return Err(format!(
                "line {ln}: expected 'ITEM: TIMESTEP', found {}",
                shown(l)
            ));
        }
    };
    let mut n: Option<(u64, usize)> = None;
    let mut bounds: Option<(Vec2, Vec2, Real, [bool; 2])> = None;
    let (hl, cols) = loop {
        let (ln, l) = lines.need("'ITEM: ATOMS'")?;
        if l.starts_with("ITEM: NUMBER OF ATOMS") {
            if n.is_some() {
                return Err(format!("line {ln}: a second 'ITEM: NUMBER OF ATOMS'"));
            }
            let (vl, v) = lines.need("the atom count")?;
            n = Some((
                count(v.split_whitespace().next(), "NUMBER OF ATOMS", vl)?,
                vl,
            ));
        } else if let Some(rest) = l.strip_prefix("ITEM: BOX BOUNDS") {
            if bounds.is_some() {
                return Err(format!("line {ln}: a second 'ITEM: BOX BOUNDS'"));
            }
            bounds = Some(box_bounds(lines, rest, ln)?);
        } else if let Some(rest) = l.strip_prefix("ITEM: ATOMS") {
            break (ln, Columns::parse(rest, ln, angle)?);
        } else {
            return Err(format!(
                "line {ln}: expected 'ITEM: NUMBER OF ATOMS', 'ITEM: BOX BOUNDS' or 'ITEM: ATOMS', found {}",
                shown(l)
            ));
        }
    };
    let (n, nl) = n.ok_or(format!(
        "line {start}: the frame has no 'ITEM: NUMBER OF ATOMS' before its atoms (line {hl})"
    ))?;
    let (lo, hi, tilt, periodic) = bounds.ok_or(format!(
        "line {start}: the frame has no 'ITEM: BOX BOUNDS' before its atoms (line {hl})"
    ))?;
    // Storage grows with the rows read, never with the declared count.
    let mut f = Frame {
        timestep,
        time,
        line: start,
        lo,
        hi,
        tilt,
        periodic,
        id: Vec::new(),
        x: Vec::new(),
        radius: Vec::new(),
        v: cols.v.map(|_| Vec::new()),
        omega: cols.w.map(|_| Vec::new()),
        angle: cols.angle.map(|_| Vec::new()),
    };
    let mut seen: HashMap<u64, usize> = HashMap::new();
    let name = |c: usize| format!("column {} '{}'", c + 1, cols.names[c]);
    for row in 0..n {
        let Some((ln, l)) = lines.next() else {
            return Err(format!(
                "line {}: the file ends after {row} of the {n} atoms the frame declares (line {nl})",
                lines.last + 1
            ));
        };
        if l.starts_with("ITEM:") {
            return Err(format!(
                "line {ln}: {} after {row} of the {n} atoms the frame declares (line {nl})",
                shown(l.trim_end())
            ));
        }
        let tok: Vec<&str> = l.split_whitespace().collect();
        if tok.len() != cols.n {
            return Err(format!(
                "line {ln}: {} values, but 'ITEM: ATOMS' (line {hl}) names {} columns",
                tok.len(),
                cols.n
            ));
        }
        let get = |c: usize| real(Some(tok[c]), &name(c), ln);
        let id = count(Some(tok[cols.id]), &name(cols.id), ln)?;
        if let Some(first) = seen.insert(id, ln) {
            return Err(format!(
                "line {ln}, {}: atom id {id} appears twice in the frame (first on line {first})",
                name(cols.id)
            ));
        }
        let (mut x, mut y) = (get(cols.x)?, get(cols.y)?);
        if cols.scaled {
            (x, y) = (
                lo.x + x * (hi.x - lo.x) + y * tilt,
                lo.y + y * (hi.y - lo.y),
            );
            if !(x.is_finite() && y.is_finite()) {
                return Err(format!(
                    "line {ln}, {}: the scaled position is out of range",
                    name(cols.x)
                ));
            }
        }
        let r = get(cols.r)?;
        if r <= 0.0 {
            return Err(format!(
                "line {ln}, {}: {} must be positive",
                name(cols.r),
                shown(tok[cols.r])
            ));
        }
        f.id.push(id);
        f.x.push(Vec2::new(x, y));
        f.radius.push(if cols.diameter { 0.5 * r } else { r });
        if let (Some(v), Some((a, b))) = (f.v.as_mut(), cols.v) {
            v.push(Vec2::new(get(a)?, get(b)?));
        }
        if let (Some(w), Some(c)) = (f.omega.as_mut(), cols.w) {
            w.push(get(c)?);
        }
        if let (Some(t), Some(c)) = (f.angle.as_mut(), cols.angle) {
            t.push(get(c)?);
        }
    }
    if let Some(l) = lines.peek() {
        let t = l.trim();
        if !t.is_empty() && !t.starts_with("ITEM:") {
            return Err(format!(
                "line {}: a row beyond the {n} atoms the frame declares (line {nl})",
                lines.last + 1
            ));
        }
    }
    Ok(f)
}

/// The three lines after `ITEM: BOX BOUNDS <flags>` (line `ln`): the
/// lower and upper corners of the untilted box, its `xy` tilt, and the
/// periodicity in x and y.
fn box_bounds(
    lines: &mut Lines,
    flags: &str,
    ln: usize,
) -> Result<(Vec2, Vec2, Real, [bool; 2]), String> {
    let flags: Vec<&str> = flags.split_whitespace().collect();
    let triclinic = flags.iter().any(|f| ["xy", "xz", "yz"].contains(f));
    let flags: Vec<&str> = flags
        .into_iter()
        .filter(|f| !["xy", "xz", "yz"].contains(f))
        .collect();
    let pp = |i: usize| flags.get(i).map(|f| *f == "pp").unwrap_or(false);
    let per = if triclinic { 3 } else { 2 };
    let mut b = [[0.0; 3]; 3];
    for (d, row) in b.iter_mut().enumerate() {
        let axis = ["x", "y", "z"][d];
        let (bl, text) = lines.need(&format!("the {axis} bounds of the box"))?;
        let tok: Vec<&str> = text.split_whitespace().collect();
        if tok.len() != per {
            return Err(format!(
                "line {bl}, {axis} box bounds: {} values, expected {}",
                tok.len(),
                if triclinic { "'lo hi tilt'" } else { "'lo hi'" }
            ));
        }
        let tilt = ["xy", "xz", "yz"][d];
        for (k, name) in [format!("{axis}lo"), format!("{axis}hi"), tilt.to_string()]
            .iter()
            .take(per)
            .enumerate()
        {
            row[k] = real(Some(tok[k]), name, bl)?;
        }
        if d > 0 && row[2] != 0.0 {
            return Err(format!(
                "line {bl}, {tilt}: a tilt out of the xy plane ({}); only the xy tilt of a 2-D box is read",
                row[2]
            ));
        }
    }
    // LAMMPS writes the bounding box of a tilted box: take the tilt out.
    let xy = b[0][2];
    let (xlo, xhi) = (b[0][0] - xy.min(0.0), b[0][1] - xy.max(0.0));
    for (d, (lo, hi)) in [(xlo, xhi), (b[1][0], b[1][1])].iter().enumerate() {
        let axis = ["x", "y"][d];
        if !(hi > lo && (hi - lo).is_finite()) {
            return Err(format!(
                "line {}, {axis} box bounds: {axis}hi = {hi} must exceed {axis}lo = {lo}{}",
                ln + 1 + d,
                if d == 0 && xy != 0.0 {
                    " (without the tilt)"
                } else {
                    ""
                }
            ));
        }
    }
    Ok((
        Vec2::new(xlo, b[1][0]),
        Vec2::new(xhi, b[1][1]),
        xy,
        [pp(0), pp(1)],
    ))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) const TWO: &str = "ITEM: TIMESTEP
10
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp pp pp
0 4
0 2
-0.5 0.5
ITEM: ATOMS id type x y z diameter vx vy omegaz
2 1 1.0 1.0 0 1.0 0.5 0 0.1
1 1 0.5 0.25 0 0.8 0 0 0
ITEM: TIMESTEP
20
ITEM: NUMBER OF ATOMS
1
ITEM: BOX BOUNDS ff pp pp
0 4
0 2
-0.5 0.5
ITEM: ATOMS id xs ys radius
7 0.5 0.5 0.3
";

    #[test]
    fn frames_columns_and_units() {
        let f = parse(TWO).unwrap();
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].timestep, 10);
        assert_eq!(f[0].id, vec![2, 1]);
        assert_eq!(f[0].radius, vec![0.5, 0.4]);
        assert_eq!(f[0].periodic, [true, true]);
        assert_eq!(f[0].v.as_ref().unwrap()[0], Vec2::new(0.5, 0.0));
        assert_eq!(f[0].omega.as_ref().unwrap()[0], 0.1);
        assert_eq!(f[1].x[0], Vec2::new(2.0, 1.0));
        assert_eq!(f[1].periodic, [false, true]);
        assert_eq!(f[1].line, 12);
        assert!(f[1].v.is_none());
        assert_eq!(f[0].h(), Mat2::new(4.0, 0.0, 0.0, 2.0));
    }

    #[test]
    fn a_tilted_box_is_read_without_its_tilt_in_the_bounds() {
        // LAMMPS writes xlo_bound = xlo + min(0, xy), xhi_bound = xhi +
        // max(0, xy).
        let t = TWO.replace(
            "ITEM: BOX BOUNDS pp pp pp\n0 4\n0 2\n-0.5 0.5",
            "ITEM: BOX BOUNDS xy xz yz pp pp pp\n-1 4 -1\n0 2 0\n-0.5 0.5 0",
        );
        let f = parse(&t).unwrap();
        assert_eq!(
            (f[0].lo, f[0].hi, f[0].tilt),
            (Vec2::new(0.0, 0.0), Vec2::new(4.0, 2.0), -1.0)
        );
        assert_eq!(f[0].h(), Mat2::new(4.0, -1.0, 0.0, 2.0));
        assert_eq!(f[0].periodic, [true, true]);
        let e = parse(&t.replace("0 2 0\n", "0 2 0.5\n")).unwrap_err();
        assert!(
            e.contains("line 7, xz") && e.contains("out of the xy plane"),
            "{e}"
        );
    }

    #[test]
    fn units_and_time_items_are_read() {
        let f = parse(&format!("ITEM: UNITS\nlj\nITEM: TIME\n0.25\n{TWO}")).unwrap();
        assert_eq!(f[0].time, Some(0.25));
        assert_eq!(f[0].line, 5);
    }

    #[test]
    fn broken_dumps_say_where() {
        let err = |t: &str| parse(t).unwrap_err();
        assert!(err("").contains("no frames"));
        let e = err(&TWO.replace("0.5 0.25", "0.5 nan"));
        assert!(
            e.contains("line 11, column 4 'y'") && e.contains("not finite"),
            "{e}"
        );
        let e = err(&TWO.replace(" diameter", " mass"));
        assert!(
            e.contains("line 9 (ITEM: ATOMS)") && e.contains("radius"),
            "{e}"
        );
        let e = err(&TWO.replace("ITEM: NUMBER OF ATOMS\n2", "ITEM: NUMBER OF ATOMS\n3"));
        assert!(
            e.contains("line 12") && e.contains("after 2 of the 3"),
            "{e}"
        );
        let e = err(&TWO.replace("1 1 0.5 0.25", "2 1 0.5 0.25"));
        assert!(
            e.contains("line 11") && e.contains("atom id 2 appears twice"),
            "{e}"
        );
        assert!(e.contains("first on line 10"), "{e}");
        let e = err(&TWO.replace("0.5 0 0.1", "0.5 0"));
        assert!(
            e.contains("line 10: 8 values") && e.contains("9 columns"),
            "{e}"
        );
        let e = err(&TWO.replace("0 2\n-0.5", "2 2\n-0.5"));
        assert!(e.contains("line 7, y box bounds"), "{e}");
        let e = err(&TWO.replace(
            "0 4\n0 2\n-0.5 0.5\nITEM: ATOMS id type",
            "0 4\n0 inf\n-0.5 0.5\nITEM: ATOMS id type",
        ));
        assert!(e.contains("line 7, yhi") && e.contains("not finite"), "{e}");
    }

    #[test]
    fn a_huge_declared_count_reserves_nothing() {
        // 10^12 declared, one row: refused at the end of the file, not by an
        // allocation failure.
        let t = TWO.replace(
            "ITEM: NUMBER OF ATOMS\n1\n",
            "ITEM: NUMBER OF ATOMS\n1000000000000\n",
        );
        let e = parse(&t).unwrap_err();
        assert!(e.contains("after 1 of the 1000000000000 atoms"), "{e}");
        let t = TWO.replace(
            "ITEM: NUMBER OF ATOMS\n2\n",
            "ITEM: NUMBER OF ATOMS\n18446744073709551615\n",
        );
        let e = parse(&t).unwrap_err();
        assert!(
            e.contains("line 12: 'ITEM: TIMESTEP' after 2 of the"),
            "{e}"
        );
        let t = TWO.replace(
            "ITEM: NUMBER OF ATOMS\n2\n",
            "ITEM: NUMBER OF ATOMS\n18446744073709551616\n",
        );
        let e = parse(&t).unwrap_err();
        assert!(e.contains("line 4, NUMBER OF ATOMS"), "{e}");
    }
}
