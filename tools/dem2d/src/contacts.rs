//! A contact list given with `dem2d analyse --contacts FILE`, instead of
//! the overlaps: a LAMMPS `dump local` of `compute pair/local` and
//! `compute property/local patom1 patom2` (or a LIGGGHTS `pair/gran/local`
//! dump), or a CSV file.
//!
//! - **LAMMPS/LIGGGHTS**: frames of `ITEM: TIMESTEP`, `ITEM: NUMBER OF
//!   ENTRIES`, `ITEM: BOX BOUNDS` (three lines, ignored) and `ITEM: ENTRIES
//!   <names>`. The frame whose timestep is the analysed frame's is used (a
//!   file of one frame is used whatever its timestep).
//! - **CSV**: a header line of comma-separated names, then one contact per
//!   line.
//!
//! Columns, by name: the two atom ids (`id1 id2`, `patom1 patom2`,
//! `c_ids[1] c_ids[2]`, or the first two names given with
//! `--contact-columns`), optionally the normal force (`fn`, `force`,
//! `c_force`, or the third name given; every listed contact then bears the
//! force 1 when there is none) or the contact force's components (the
//! third to fifth names given, `FX,FY[,FZ]`, as LIGGGHTS' `pair/gran/local
//! force` writes them: the normal force is then the size of their
//! projection on the branch vector), and optionally the image shift of the
//! second atom (`sx sy`: it sits at `x2 + h (sx, sy)`; otherwise the image
//! nearest to the first atom). Every refusal names the line and the field;
//! memory follows the rows actually read.

use dem2d::geom::Real;
use std::collections::HashMap;

/// One listed contact.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRow {
    /// The two atom ids.
    pub ids: [u64; 2],
    /// The image shift of the second atom, when listed.
    pub shift: Option<[i32; 2]>,
    /// The normal force (1 when the file lists none).
    pub force: Real,
    /// The force's x and y components, when listed instead of the normal
    /// force (the normal force is then their projection on the branch).
    pub vector: Option<[Real; 2]>,
    /// The line of the row (1-based).
    pub line: usize,
}

/// The contacts of a file, with whether it gave forces.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactList {
    /// The rows.
    pub rows: Vec<ContactRow>,
    /// Whether the file has a force column.
    pub forces: bool,
    /// The file, for messages (set by the caller).
    pub source: String,
}

fn shown(s: &str) -> String {
    let t: String = s.chars().take(40).collect();
    if t.len() < s.len() {
        format!("'{t}...'")
    } else {
        format!("'{t}'")
    }
}

/// Which column holds what.
struct Map {
    n: usize,
    ids: [usize; 2],
    force: Option<usize>,
    vector: Option<[usize; 2]>,
    shift: Option<[usize; 2]>,
    names: Vec<String>,
}

impl Map {
    fn new(names: Vec<String>, given: Option<&[String]>, at: &str) -> Result<Map, String> {
        let col = |name: &str| names.iter().position(|c| c == name);
        for (i, c) in names.iter().enumerate() {
            if names[..i].contains(c) {
                return Err(format!("{at}: column '{c}' is named twice"));
            }
        }
        let need = |name: &str| {
            col(name).ok_or(format!(
                "{at}: no column '{name}' (the columns are {})",
                names.join(" ")
            ))
        };
        let mut vector = None;
        let (ids, force) = match given {
            Some(g) if g.len() >= 4 => {
                vector = Some([need(&g[2])?, need(&g[3])?]);
                if let Some(z) = g.get(4) {
                    need(z)?;
                }
                ([need(&g[0])?, need(&g[1])?], None)
            }
            Some(g) => (
                [need(&g[0])?, need(&g[1])?],
                g.get(2).map(|f| need(f)).transpose()?,
            ),
            None => {
                let ids = [
                    ("id1", "id2"),
                    ("patom1", "patom2"),
                    ("c_ids[1]", "c_ids[2]"),
                ]
                .iter()
                .find_map(|(a, b)| Some([col(a)?, col(b)?]))
                .ok_or(format!(
                    "{at}: no atom id columns ('id1 id2', 'patom1 patom2' or 'c_ids[1] c_ids[2]'; \
                     name others with --contact-columns)"
                ))?;
                let force = ["fn", "force", "c_force"].iter().find_map(|f| col(f));
                (ids, force)
            }
        };
        let shift = col("sx").zip(col("sy")).map(|(a, b)| [a, b]);
        Ok(Map {
            n: names.len(),
            ids,
            force,
            vector,
            shift,
            names,
        })
    }

    fn name(&self, c: usize) -> String {
        format!("column {} '{}'", c + 1, self.names[c])
    }

    fn row(&self, tok: &[&str], ln: usize) -> Result<ContactRow, String> {
        if tok.len() != self.n {
            return Err(format!(
                "line {ln}: {} values, but the header names {} columns",
                tok.len(),
                self.n
            ));
        }
        let id = |c: usize| -> Result<u64, String> {
            tok[c].parse().map_err(|_| {
                format!(
                    "line {ln}, {}: {} is not an atom id",
                    self.name(c),
                    shown(tok[c])
                )
            })
        };
        let ids = [id(self.ids[0])?, id(self.ids[1])?];
        if ids[0] == ids[1] {
            return Err(format!(
                "line {ln}: a contact of atom {} with itself",
                ids[0]
            ));
        }
        let real = |c: usize| -> Result<Real, String> {
            let v: Real = tok[c].parse().map_err(|_| {
                format!(
                    "line {ln}, {}: {} is not a number",
                    self.name(c),
                    shown(tok[c])
                )
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!(
                    "line {ln}, {}: {} is not finite",
                    self.name(c),
                    shown(tok[c])
                ))
            }
        };
        let force = match self.force {
            None => 1.0,
            Some(c) => real(c)?,
        };
        let vector = match self.vector {
            None => None,
            Some([a, b]) => Some([real(a)?, real(b)?]),
        };
        let shift = match self.shift {
            None => None,
            Some(cs) => {
                let mut s = [0i32; 2];
                for (k, c) in cs.iter().enumerate() {
                    s[k] = tok[*c]
                        .parse::<i32>()
                        .ok()
                        .filter(|v| v.abs() <= 1 << 20)
                        .ok_or(format!(
                            "line {ln}, {}: {} is not an image shift (a small integer)",
                            self.name(*c),
                            shown(tok[*c])
                        ))?;
                }
                Some(s)
            }
        };
        Ok(ContactRow {
            ids,
            shift,
            force,
            vector,
            line: ln,
        })
    }
}

/// Parses a contact file's text; `timestep` picks the frame of a LAMMPS
/// local dump, `given` names the id (and force) columns.
pub fn parse(text: &str, timestep: u64, given: Option<&[String]>) -> Result<ContactList, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty())
        .peekable();
    let Some(&(_, first)) = lines.peek() else {
        return Err("no contacts: the file is empty".into());
    };
    let list = if first.starts_with("ITEM:") {
        let mut frames = local_dump(&mut lines, given)?;
        let n = frames.len();
        match frames.iter().position(|(ts, _)| *ts == timestep) {
            Some(k) => frames.swap_remove(k).1,
            None if n == 1 => frames.swap_remove(0).1,
            None => {
                return Err(format!(
                    "no frame of the contact dump is at timestep {timestep} ({n} frames)"
                ))
            }
        }
    } else {
        let (hl, header) = lines.next().expect("a first line");
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let map = Map::new(names, given, &format!("line {hl} (the CSV header)"))?;
        let mut rows = Vec::new();
        for (ln, l) in lines {
            let tok: Vec<&str> = l.split(',').map(str::trim).collect();
            rows.push(map.row(&tok, ln)?);
        }
        ContactList {
            rows,
            forces: map.force.is_some() || map.vector.is_some(),
            source: String::new(),
        }
    };
    distinct(&list)?;
    Ok(list)
}

/// Every frame of a LAMMPS local dump, with its timestep (for a time
/// series).
pub fn parse_frames(
    text: &str,
    given: Option<&[String]>,
) -> Result<Vec<(u64, ContactList)>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty())
        .peekable();
    match lines.peek() {
        Some((_, l)) if l.starts_with("ITEM:") => {}
        _ => {
            return Err(
                "not a LAMMPS dump local (a CSV list has no timesteps to follow a run)".into(),
            )
        }
    }
    let frames = local_dump(&mut lines, given)?;
    for (_, list) in &frames {
        distinct(list)?;
    }
    Ok(frames)
}

/// Refuses a contact listed twice (either orientation).
fn distinct(list: &ContactList) -> Result<(), String> {
    let mut seen: HashMap<([u64; 2], Option<[i32; 2]>), usize> = HashMap::new();
    for r in &list.rows {
        // Either orientation: the same contact.
        let key = if r.ids[0] < r.ids[1] {
            (r.ids, r.shift)
        } else {
            ([r.ids[1], r.ids[0]], r.shift.map(|s| [-s[0], -s[1]]))
        };
        if let Some(first) = seen.insert(key, r.line) {
            return Err(format!(
                "line {}: the contact of atoms {} and {} is listed twice (first on line {first}; \
                 a LAMMPS run with newton off lists pairs across processors twice)",
                r.line, r.ids[0], r.ids[1]
            ));
        }
    }
    Ok(())
}

/// The frames of a LAMMPS local dump with their timesteps.
fn local_dump<'a>(
    lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
    given: Option<&[String]>,
) -> Result<Vec<(u64, ContactList)>, String> {
    let mut frames = Vec::new();
    while let Some((ln, l)) = lines.next() {
        if l.trim_end() != "ITEM: TIMESTEP" {
            return Err(format!(
                "line {ln}: expected 'ITEM: TIMESTEP', found {}",
                shown(l)
            ));
        }
        let (tl, t) = lines.next().ok_or(format!(
            "line {}: the file ends before the timestep",
            ln + 1
        ))?;
        let ts: u64 = t.trim().parse().map_err(|_| {
            format!(
                "line {tl}, timestep: {} is not a non-negative integer",
                shown(t)
            )
        })?;
        let mut n: Option<(u64, usize)> = None;
        let (hl, map) = loop {
            let (il, item) = lines.next().ok_or(format!(
                "line {ln}: the file ends before the frame's 'ITEM: ENTRIES'"
            ))?;
            if item.starts_with("ITEM: NUMBER OF ENTRIES") {
                let (vl, v) = lines
                    .next()
                    .ok_or(format!("line {}: the file ends before the count", il + 1))?;
                let c = v.trim().parse().map_err(|_| {
                    format!(
                        "line {vl}, NUMBER OF ENTRIES: {} is not a non-negative integer",
                        shown(v)
                    )
                })?;
                n = Some((c, vl));
            } else if item.starts_with("ITEM: BOX BOUNDS") {
                for _ in 0..3 {
                    lines
                        .next()
                        .ok_or(format!("line {il}: the file ends inside the box bounds"))?;
                }
            } else if let Some(rest) = item.strip_prefix("ITEM: ENTRIES") {
                let names = rest.split_whitespace().map(String::from).collect();
                break (
                    il,
                    Map::new(names, given, &format!("line {il} (ITEM: ENTRIES)"))?,
                );
            } else {
                return Err(format!(
                    "line {il}: expected 'ITEM: NUMBER OF ENTRIES', 'ITEM: BOX BOUNDS' or 'ITEM: ENTRIES', found {}",
                    shown(item)
                ));
            }
        };
        let (n, nl) = n.ok_or(format!(
            "line {hl}: the frame has no 'ITEM: NUMBER OF ENTRIES' before its entries"
        ))?;
        let mut rows = Vec::new();
        for row in 0..n {
            let Some((ln, l)) = lines.next_if(|(_, l)| !l.starts_with("ITEM:")) else {
                return Err(format!(
                    "line {hl}: the frame ends after {row} of the {n} entries it declares (line {nl})"
                ));
            };
            let tok: Vec<&str> = l.split_whitespace().collect();
            rows.push(map.row(&tok, ln)?);
        }
        if let Some((ln, l)) = lines.peek() {
            if !l.starts_with("ITEM:") {
                return Err(format!(
                    "line {ln}: a row beyond the {n} entries the frame declares (line {nl})"
                ));
            }
        }
        let list = ContactList {
            rows,
            forces: map.force.is_some() || map.vector.is_some(),
            source: String::new(),
        };
        frames.push((ts, list));
    }
    Ok(frames)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) const LOCAL: &str = "ITEM: TIMESTEP
10
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS pp pp pp
0 4
0 2
-0.5 0.5
ITEM: ENTRIES patom1 patom2 force
1 2 0.5
2 3 1.5
";

    #[test]
    fn local_dumps_and_csv_are_read() {
        let l = parse(LOCAL, 10, None).unwrap();
        assert!(l.forces);
        assert_eq!(l.rows[1].ids, [2, 3]);
        assert_eq!(l.rows[1].force, 1.5);
        assert_eq!(l.rows[1].line, 11);
        let c = parse("id1,id2,sx,sy\n1,2,0,1\n3,1,-1,0\n", 0, None).unwrap();
        assert!(!c.forces);
        assert_eq!(c.rows[0].shift, Some([0, 1]));
        assert_eq!(c.rows[1].force, 1.0);
        let given = ["a".to_string(), "b".to_string()];
        let c = parse("x,a,b\n0,1,2\n", 0, Some(&given)).unwrap();
        assert_eq!(c.rows[0].ids, [1, 2]);
        let given: Vec<String> = ["c[7]", "c[8]", "c[10]", "c[11]", "c[12]"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let t = LOCAL.replace(
            "patom1 patom2 force\n1 2 0.5\n2 3 1.5",
            "c[7] c[8] c[10] c[11] c[12]\n1 2 0.5 -1 0\n2 3 1.5 2 0",
        );
        let c = parse(&t, 10, Some(&given)).unwrap();
        assert!(c.forces);
        assert_eq!(c.rows[1].vector, Some([1.5, 2.0]));
    }

    #[test]
    fn broken_contact_files_say_where() {
        let err = |t: &str| parse(t, 10, None).unwrap_err();
        let e = err(&LOCAL.replace("2 3 1.5", "3 2 1.5\n2 3 1"));
        assert!(e.contains("line 12") || e.contains("beyond"), "{e}");
        let e = err(&LOCAL.replace("2 3 1.5", "2 1 1.5"));
        assert!(e.contains("line 11") && e.contains("listed twice"), "{e}");
        let e = err(&LOCAL.replace("2 3 1.5", "2 3 nan"));
        assert!(e.contains("line 11, column 3 'force'"), "{e}");
        let e = err(&LOCAL.replace("2 3 1.5", "2 2 1.5"));
        assert!(e.contains("with itself"), "{e}");
        let e = err(&LOCAL.replace("ENTRIES\n2", "ENTRIES\n1000000000000"));
        assert!(e.contains("after 2 of the 1000000000000"), "{e}");
        let two = LOCAL.replace("\n10\n", "\n5\n") + &LOCAL.replace("\n10\n", "\n11\n");
        let e = err(&two);
        assert!(
            e.contains("no frame of the contact dump is at timestep 10 (2 frames)"),
            "{e}"
        );
        assert_eq!(parse(&two, 11, None).unwrap().rows[0].line, 21);
        let e = err("id1,id2\n1,x\n");
        assert!(e.contains("line 2, column 2 'id2'"), "{e}");
    }
}
