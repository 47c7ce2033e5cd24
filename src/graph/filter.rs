//! Input validation and the load-bearing filter: drop contacts that bear no
//! load, peel particles with fewer than two contacts (repeatedly), keep the
//! largest connected component.

use super::{ends, Assembly, Domain, GraphReport, NONE};
use crate::arena::Arena;
use crate::geom::{finite2, Real, Shift};
use crate::status::{Result, Status};

/// Scratch arrays of the filter (dead once the kept network is known, so
/// they share memory with the half-edge arrays).
pub(crate) struct FilterWork<'a> {
    /// Contact indices bucketed by canonical key (duplicate check).
    pub order: &'a mut [u32],
    bearing: &'a mut [u32],
    /// CSR offsets of the adjacency (first the duplicate check's buckets).
    pub adj_off: &'a mut [u32],
    adj: &'a mut [u32],
    deg: &'a mut [u32],
    edge_alive: &'a mut [u8],
    removed: &'a mut [u8],
    stack: &'a mut [u32],
    comp: &'a mut [u32],
    image: &'a mut [Shift],
}

impl<'a> FilterWork<'a> {
    /// Only `deg` and `removed` rely on zeros; every other array is written
    /// in full (or over the part that is read) before it is read.
    pub fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        let two_c = n_c.checked_mul(2).ok_or(Status::CapacityExceeded)?;
        Ok(FilterWork {
            order: a.take_unzeroed(n_c)?,
            bearing: a.take_unzeroed(n_c)?,
            adj_off: a.take_unzeroed(n_p + 1)?,
            adj: a.take_unzeroed(two_c)?,
            deg: a.take(n_p)?,
            edge_alive: a.take_unzeroed(n_c)?,
            removed: a.take(n_p)?,
            stack: a.take_unzeroed(n_p)?,
            comp: a.take_unzeroed(n_p)?,
            image: a.take_unzeroed(n_p)?,
        })
    }
}

/// The filter's results, part of the finished graph.
pub(crate) struct KeptWork<'a> {
    kept_edges: &'a mut [u32],
    node_kept: &'a mut [u8],
}

impl<'a> KeptWork<'a> {
    /// Both written before they are read (`kept_edges` over the part that
    /// is kept).
    pub fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        Ok(KeptWork {
            kept_edges: a.take_unzeroed(n_c)?,
            node_kept: a.take_unzeroed(n_p)?,
        })
    }
}

/// The kept network: input contact index of each kept edge, and a kept
/// flag per particle.
pub(crate) struct Kept<'a> {
    pub edge_contact: &'a mut [u32],
    pub node_kept: &'a mut [u8],
}

/// Canonical key of a contact, equal for `(i, j, n)` and `(j, i, -n)`.
fn canonical(pair: [u32; 2], n: Shift) -> (u32, u32, i64, i64) {
    let (a, b) = (n[0] as i64, n[1] as i64);
    let [i, j] = pair;
    if i < j {
        (i, j, a, b)
    } else if i > j {
        (j, i, -a, -b)
    } else {
        let (p, q) = core::cmp::max((a, b), (-a, -b));
        (i, i, p, q)
    }
}

/// Checks lengths, values, indices, shifts, self and duplicate contacts;
/// `order` (one per contact) and `offsets` (one per particle plus one) are
/// scratch.
pub(crate) fn validate(
    asm: &Assembly,
    threshold: Real,
    order: &mut [u32],
    offsets: &mut [u32],
) -> Result<()> {
    let n_p = asm.positions.len();
    let n_c = asm.pairs.len();
    if asm.radii.len() != n_p
        || asm.forces.len() != n_c
        || !(asm.shifts.is_empty() || asm.shifts.len() == n_c)
    {
        return Err(Status::LengthMismatch);
    }
    if n_p == 0 || n_c == 0 {
        return Err(Status::EmptyGraph);
    }
    // Half-edge ids (2 n_c) and particle ids must fit in u32.
    if n_p >= NONE as usize || n_c >= (NONE / 2) as usize {
        return Err(Status::CapacityExceeded);
    }
    if let Domain::Periodic(h) = asm.domain {
        if !h.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        let det = h.determinant();
        if !det.is_finite() || det <= 0.0 {
            return Err(Status::DegenerateCell);
        }
    }
    if !threshold.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    for (x, &r) in asm.positions.iter().zip(asm.radii) {
        if !finite2(*x) || !r.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if r <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
    }
    if asm.forces.iter().any(|f| !f.is_finite()) {
        return Err(Status::NonFiniteInput);
    }
    for (c, &[i, j]) in asm.pairs.iter().enumerate() {
        let n = asm.shift(c);
        super::check_contact([i, j], n, n_p, asm.domain)?;
        if i == j && n == [0, 0] {
            return Err(Status::SelfContact);
        }
    }
    duplicates(asm, order, offsets)
}

/// `DuplicateContact` when two contacts have the same canonical key. The
/// contacts are bucketed by their smaller particle (a counting sort, O(N))
/// and compared within each bucket: pairwise for the few a particle usually
/// has, by sorting beyond, so a hub of many contacts stays O(k log k).
fn duplicates(asm: &Assembly, order: &mut [u32], offsets: &mut [u32]) -> Result<()> {
    let first = |c: usize| {
        let [i, j] = asm.pairs[c];
        i.min(j) as usize
    };
    offsets.fill(0);
    for c in 0..asm.pairs.len() {
        offsets[first(c) + 1] += 1;
    }
    for v in 1..offsets.len() {
        offsets[v] += offsets[v - 1];
    }
    for c in 0..asm.pairs.len() {
        let b = &mut offsets[first(c)];
        order[*b as usize] = c as u32;
        *b += 1;
    }
    // `offsets[v]` is now the end of bucket `v`, the start of bucket `v + 1`.
    let key = |c: u32| canonical(asm.pairs[c as usize], asm.shift(c as usize));
    let mut start = 0usize;
    for &end in &offsets[..offsets.len() - 1] {
        let end = end as usize;
        let bucket = &mut order[start..end];
        if bucket.len() > 16 {
            bucket.sort_unstable_by_key(|&c| key(c));
            if bucket.windows(2).any(|w| key(w[0]) == key(w[1])) {
                return Err(Status::DuplicateContact);
            }
        } else {
            for a in 0..bucket.len() {
                let ka = key(bucket[a]);
                if bucket[a + 1..].iter().any(|&c| key(c) == ka) {
                    return Err(Status::DuplicateContact);
                }
            }
        }
        start = end;
    }
    Ok(())
}

/// Runs the filter; fills `report` (all but `cells`).
pub(crate) fn filter<'a>(
    asm: &Assembly,
    threshold: Real,
    w: FilterWork<'_>,
    out: KeptWork<'a>,
    report: &mut GraphReport,
) -> Result<Kept<'a>> {
    let n_p = asm.positions.len();
    // 1. Load-bearing contacts.
    let mut n_b = 0usize;
    for (c, &f) in asm.forces.iter().enumerate() {
        if f > threshold {
            w.bearing[n_b] = c as u32;
            n_b += 1;
        }
    }
    report.bearing_contacts = n_b as u32;
    let bearing = &w.bearing[..n_b];

    // 2. Adjacency (CSR) of the bearing contacts: entry 2e / 2e+1 leaves
    //    pairs[c][0] / pairs[c][1].
    for &c in bearing {
        let [i, j] = asm.pairs[c as usize];
        w.deg[i as usize] += 1;
        w.deg[j as usize] += 1;
    }
    w.adj_off[0] = 0;
    for v in 0..n_p {
        w.adj_off[v + 1] = w.adj_off[v] + w.deg[v];
    }
    for v in 0..n_p {
        w.stack[v] = w.adj_off[v]; // fill cursor
    }
    for (e, &c) in bearing.iter().enumerate() {
        let [i, j] = asm.pairs[c as usize];
        for (end, v) in [(0u32, i), (1, j)] {
            let slot = &mut w.stack[v as usize];
            w.adj[*slot as usize] = 2 * e as u32 + end;
            *slot += 1;
        }
    }
    w.edge_alive[..n_b].fill(1);

    // 3. Peel particles with fewer than two contacts, repeatedly (a loop
    //    contact to the particle's own image counts twice).
    let mut top = 0usize;
    let mut rattlers = 0u32;
    for v in 0..n_p {
        if w.deg[v] < 2 {
            w.removed[v] = 1;
            rattlers += 1;
            w.stack[top] = v as u32;
            top += 1;
        }
    }
    while top > 0 {
        top -= 1;
        let v = w.stack[top] as usize;
        for k in w.adj_off[v]..w.adj_off[v + 1] {
            let a = w.adj[k as usize];
            let e = (a >> 1) as usize;
            if w.edge_alive[e] == 0 {
                continue;
            }
            w.edge_alive[e] = 0;
            let (_, other, _) = ends(asm, bearing, a);
            if other == v {
                continue;
            }
            w.deg[other] -= 1;
            if w.removed[other] == 0 && w.deg[other] < 2 {
                w.removed[other] = 1;
                rattlers += 1;
                w.stack[top] = other as u32;
                top += 1;
            }
        }
    }
    report.rattlers = rattlers;

    // 4. Connected components of what is left, with integer image labels
    //    (unwrapped position x_v + h image_v); keep the largest by nodes,
    //    then edges, then first found.
    w.comp.fill(NONE);
    let mut n_comp = 0u32;
    let mut best = (NONE, 0u32, 0u32); // (component, nodes, half-edges)
    let mut alive_nodes = 0u32;
    for s in 0..n_p {
        if w.removed[s] != 0 || w.comp[s] != NONE {
            continue;
        }
        let cid = n_comp;
        n_comp += 1;
        w.comp[s] = cid;
        w.image[s] = [0, 0];
        w.stack[0] = s as u32;
        let mut top = 1usize;
        let (mut nodes, mut halves) = (0u32, 0u32);
        while top > 0 {
            top -= 1;
            let v = w.stack[top] as usize;
            nodes += 1;
            for k in w.adj_off[v]..w.adj_off[v + 1] {
                let a = w.adj[k as usize];
                if w.edge_alive[(a >> 1) as usize] == 0 {
                    continue;
                }
                halves += 1;
                // Entry `a` sits in the list of its origin: `from == v`.
                let (from, to, n) = ends(asm, bearing, a);
                debug_assert_eq!(from, v);
                if w.comp[to] == NONE {
                    w.comp[to] = cid;
                    let iv = w.image[v];
                    w.image[to] = [
                        iv[0].checked_add(n[0]).ok_or(Status::InvalidArgument)?,
                        iv[1].checked_add(n[1]).ok_or(Status::InvalidArgument)?,
                    ];
                    w.stack[top] = to as u32;
                    top += 1;
                }
            }
        }
        alive_nodes += nodes;
        if nodes > best.1 || (nodes == best.1 && halves > best.2) {
            best = (cid, nodes, halves);
        }
    }
    if best.0 == NONE {
        return Err(Status::EmptyGraph);
    }
    report.floating_clusters = n_comp - 1;
    report.floating_particles = alive_nodes - best.1;
    report.nodes = best.1;

    // 5. Keep the best component; on a torus it must wrap in both
    //    directions (its cycles' net image shifts span a rank-2 lattice).
    let mut n_k = 0usize;
    let mut first_cycle: Option<[i64; 2]> = None;
    let mut rank2 = false;
    for e in 0..n_b {
        if w.edge_alive[e] == 0 {
            continue;
        }
        let (i, j, n) = ends(asm, bearing, 2 * e as u32);
        if w.comp[i] != best.0 {
            continue;
        }
        out.kept_edges[n_k] = bearing[e];
        n_k += 1;
        let (si, sj) = (w.image[i], w.image[j]);
        let cyc = [
            si[0] as i64 + n[0] as i64 - sj[0] as i64,
            si[1] as i64 + n[1] as i64 - sj[1] as i64,
        ];
        if cyc != [0, 0] {
            match first_cycle {
                None => first_cycle = Some(cyc),
                Some(f) => rank2 |= f[0] * cyc[1] - f[1] * cyc[0] != 0,
            }
        }
    }
    report.edges = n_k as u32;
    if matches!(asm.domain, Domain::Periodic(_)) && !rank2 {
        return Err(Status::EmptyGraph);
    }
    for v in 0..n_p {
        out.node_kept[v] = (w.removed[v] == 0 && w.comp[v] == best.0) as u8;
    }
    Ok(Kept {
        edge_contact: &mut out.kept_edges[..n_k],
        node_kept: out.node_kept,
    })
}
