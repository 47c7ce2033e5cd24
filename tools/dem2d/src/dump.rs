//! Readers for LAMMPS and LIGGGHTS text dump files (`dump custom` / `dump
//! atom` style frames), so that a host simulation can be analysed after the
//! fact.
//!
//! A frame must give `id`, `x` and `y` (or scaled `xs`, `ys`) and either
//! `radius` or `diameter`; `vx`, `vy` and `omegaz` are used when present.
//! The box must be orthogonal (`ITEM: BOX BOUNDS` with two numbers per
//! line); `pp` in the first two directions makes it periodic. The z
//! coordinate is ignored (a monolayer or a `dimension 2` run).

use dem2d::geom::{Mat2, Real, Vec2};

/// One frame, rows in the file's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The timestep of the frame.
    pub timestep: u64,
    /// Box lower corner (x, y).
    pub lo: Vec2,
    /// Box upper corner (x, y).
    pub hi: Vec2,
    /// Periodic in x and in y.
    pub periodic: [bool; 2],
    /// Atom ids.
    pub id: Vec<u64>,
    /// Positions.
    pub x: Vec<Vec2>,
    /// Radii.
    pub radius: Vec<Real>,
    /// Velocities, when dumped.
    pub v: Option<Vec<Vec2>>,
    /// Spins about z, when dumped.
    pub omega: Option<Vec<Real>>,
}

impl Frame {
    /// The cell matrix of the box.
    pub fn h(&self) -> Mat2 {
        Mat2::new(self.hi.x - self.lo.x, 0.0, 0.0, self.hi.y - self.lo.y)
    }
}

fn num<T: std::str::FromStr>(s: Option<&str>, what: &str, line: usize) -> Result<T, String> {
    s.ok_or_else(|| format!("line {line}: missing {what}"))?
        .parse()
        .map_err(|_| format!("line {line}: bad {what}"))
}

/// Parses every frame of a dump file's text.
pub fn parse(text: &str) -> Result<Vec<Frame>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        if !lines[k].starts_with("ITEM: TIMESTEP") {
            return Err(format!("line {}: expected 'ITEM: TIMESTEP'", k + 1));
        }
        let timestep: u64 = num(lines.get(k + 1).map(|s| s.trim()), "timestep", k + 2)?;
        k += 2;
        let mut n: Option<usize> = None;
        let mut bounds: Option<(Vec2, Vec2, [bool; 2])> = None;
        loop {
            let l = *lines
                .get(k)
                .ok_or_else(|| format!("line {}: frame ends before its atoms", k + 1))?;
            if l.starts_with("ITEM: NUMBER OF ATOMS") {
                n = Some(num(
                    lines.get(k + 1).map(|s| s.trim()),
                    "atom count",
                    k + 2,
                )?);
                k += 2;
            } else if let Some(rest) = l.strip_prefix("ITEM: BOX BOUNDS") {
                let flags: Vec<&str> = rest.split_whitespace().collect();
                if flags.iter().any(|f| ["xy", "xz", "yz"].contains(f)) {
                    return Err(format!("line {}: triclinic boxes are not read yet", k + 1));
                }
                let pp = |i: usize| flags.get(i).map(|f| *f == "pp").unwrap_or(false);
                let mut lohi = [[0.0; 2]; 2];
                for (d, row) in lohi.iter_mut().enumerate() {
                    let mut it = lines
                        .get(k + 1 + d)
                        .ok_or_else(|| format!("line {}: missing box bounds", k + 2 + d))?
                        .split_whitespace();
                    row[0] = num(it.next(), "box bound", k + 2 + d)?;
                    row[1] = num(it.next(), "box bound", k + 2 + d)?;
                }
                bounds = Some((
                    Vec2::new(lohi[0][0], lohi[1][0]),
                    Vec2::new(lohi[0][1], lohi[1][1]),
                    [pp(0), pp(1)],
                ));
                k += 4;
            } else if l.starts_with("ITEM: ATOMS") {
                break;
            } else {
                return Err(format!("line {}: unexpected '{l}'", k + 1));
            }
        }
        let n = n.ok_or("a frame without 'ITEM: NUMBER OF ATOMS'")?;
        let (lo, hi, periodic) = bounds.ok_or("a frame without 'ITEM: BOX BOUNDS'")?;
        let cols: Vec<&str> = lines[k]["ITEM: ATOMS".len()..].split_whitespace().collect();
        let col = |name: &str| cols.iter().position(|c| *c == name);
        let id_c = col("id").ok_or("the dump has no 'id' column")?;
        let (xc, yc, scaled) = match (col("x"), col("y"), col("xs"), col("ys")) {
            (Some(a), Some(b), _, _) => (a, b, false),
            (_, _, Some(a), Some(b)) => (a, b, true),
            _ => return Err("the dump has no 'x y' (or 'xs ys') columns".into()),
        };
        let (rc, diam) = match (col("radius"), col("diameter")) {
            (Some(c), _) => (c, false),
            (_, Some(c)) => (c, true),
            _ => return Err("the dump has no 'radius' or 'diameter' column".into()),
        };
        let vcols = col("vx").zip(col("vy"));
        let wc = col("omegaz");
        let mut f = Frame {
            timestep,
            lo,
            hi,
            periodic,
            id: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            radius: Vec::with_capacity(n),
            v: vcols.map(|_| Vec::with_capacity(n)),
            omega: wc.map(|_| Vec::with_capacity(n)),
        };
        for a in 0..n {
            let ln = k + 2 + a;
            let row: Vec<&str> = lines
                .get(k + 1 + a)
                .ok_or_else(|| format!("line {ln}: the frame has fewer than {n} atoms"))?
                .split_whitespace()
                .collect();
            let g = |c: usize, what: &str| -> Result<Real, String> {
                let v: Real = num(row.get(c).copied(), what, ln)?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(format!("line {ln}: {what} is not finite"))
                }
            };
            f.id.push(num(row.get(id_c).copied(), "id", ln)?);
            let (mut x, mut y) = (g(xc, "x")?, g(yc, "y")?);
            if scaled {
                x = lo.x + x * (hi.x - lo.x);
                y = lo.y + y * (hi.y - lo.y);
            }
            f.x.push(Vec2::new(x, y));
            let r = g(rc, "radius")?;
            if r <= 0.0 {
                return Err(format!("line {ln}: radius must be positive"));
            }
            f.radius.push(if diam { 0.5 * r } else { r });
            if let (Some(v), Some((a, b))) = (f.v.as_mut(), vcols) {
                v.push(Vec2::new(g(a, "vx")?, g(b, "vy")?));
            }
            if let (Some(w), Some(c)) = (f.omega.as_mut(), wc) {
                w.push(g(c, "omegaz")?);
            }
        }
        k += 1 + n;
        frames.push(f);
    }
    if frames.is_empty() {
        return Err("no frames in the dump".into());
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = "ITEM: TIMESTEP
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
        assert!(f[1].v.is_none());
        assert_eq!(f[0].h(), Mat2::new(4.0, 0.0, 0.0, 2.0));
    }

    #[test]
    fn broken_dumps_say_where() {
        assert!(parse("").unwrap_err().contains("no frames"));
        let e = parse(&TWO.replace("0.5 0.25", "0.5 nan")).unwrap_err();
        assert!(e.contains("line 11"), "{e}");
        let e = parse(&TWO.replace(" diameter", " mass")).unwrap_err();
        assert!(e.contains("radius"), "{e}");
        let e = parse(&TWO.replace("ITEM: NUMBER OF ATOMS\n2", "ITEM: NUMBER OF ATOMS\n3"))
            .unwrap_err();
        assert!(e.contains("line"), "{e}");
    }
}
