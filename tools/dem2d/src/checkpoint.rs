//! The run's checkpoint file: the scene's own checkpoint (versioned and
//! checksummed by the kernel) wrapped with the loading's progress, the
//! records so far and the summary lines, under a checksum of its own.

use crate::experiment::Loading;
use crate::scene_file::SceneFile;
use dem2d::geom::{Mat2, Real};
use dem2d::protocol::{Biaxial, BiaxialRun, CompactionReport, IncrementRecord};
use dem2d::scene::{checkpoint_checksum as fnv1a, Scene};

const MAGIC: &[u8; 8] = b"DEM2DRUN";
/// 2: the scene file and the code version the run was made with.
const VERSION: u32 = 2;

/// The code that wrote a checkpoint: a resumed run must be the same code
/// for its results to be those of one uninterrupted run.
pub(crate) fn code_version() -> String {
    let (a, b, c) = dem2d::VERSION;
    format!(
        "dem2d {a}.{b}.{c} (dem2d-cli {})",
        env!("CARGO_PKG_VERSION")
    )
}

/// The scene file as a checkpoint records it: its TOML without the output
/// folder (which may move).
fn identity(sf: &SceneFile) -> String {
    let mut sf = sf.clone();
    sf.output = String::new();
    sf.to_toml()
}

/// The first field (dotted) whose values differ between two TOML
/// documents, with both values; `None` when they agree.
pub(crate) fn first_difference(a: &str, b: &str) -> Option<(String, String, String)> {
    fn walk(
        path: &str,
        a: Option<&toml::Value>,
        b: Option<&toml::Value>,
    ) -> Option<(String, String, String)> {
        let show = |v: Option<&toml::Value>| v.map_or("(absent)".to_string(), |v| v.to_string());
        match (a, b) {
            (Some(toml::Value::Table(x)), Some(toml::Value::Table(y))) => {
                let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
                keys.sort();
                keys.dedup();
                keys.into_iter().find_map(|k| {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(&p, x.get(k), y.get(k))
                })
            }
            (x, y) if x == y => None,
            (x, y) => Some((path.to_string(), show(x), show(y))),
        }
    }
    let (a, b) = (
        a.parse::<toml::Table>().ok()?,
        b.parse::<toml::Table>().ok()?,
    );
    walk(
        "",
        Some(&toml::Value::Table(a)),
        Some(&toml::Value::Table(b)),
    )
}

/// Refuses a checkpoint written by other code or for another scene file,
/// naming what differs.
pub(crate) fn check_origin(code: &str, scene: &str, current_scene: &str) -> Result<(), String> {
    let here = code_version();
    if code != here {
        return Err(format!(
            "checkpoint: written by {code}, this is {here}; start the run afresh"
        ));
    }
    if scene != current_scene {
        return Err(match first_difference(scene, current_scene) {
            Some((field, was, now)) => format!(
                "checkpoint: made for another scene: {field} = {was} in the checkpoint, {now} in scene.toml"
            ),
            None => "checkpoint: made for another scene file".into(),
        });
    }
    Ok(())
}

pub(crate) struct W(pub(crate) Vec<u8>);

impl W {
    pub(crate) fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn f(&mut self, v: Real) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn m(&mut self, m: &Mat2) {
        m.iter().for_each(|v| self.f(*v));
    }
    pub(crate) fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
    fn report(&mut self, r: &CompactionReport) {
        self.u64(r.steps);
        for v in [r.pressure, r.void_ratio, r.unbalanced_ratio, r.coordination] {
            self.f(v);
        }
        self.u64(r.converged as u64);
    }
}

pub(crate) struct R<'b>(pub(crate) &'b [u8], pub(crate) usize);

/// A new checkpoint: `magic` and the format `version`, then the caller's
/// fields, then [`seal`].
pub(crate) fn begin(magic: &[u8; 8], version: u32) -> W {
    let mut w = W(magic.to_vec());
    w.0.extend_from_slice(&version.to_le_bytes());
    w
}

/// Ends a checkpoint with the FNV-1a checksum of everything before it.
pub(crate) fn seal(mut w: W) -> Vec<u8> {
    let sum = fnv1a(&w.0);
    w.u64(sum);
    w.0
}

/// Checks a checkpoint's magic (`what` names its kind in the error), its
/// checksum and its format version; returns a reader at its first field.
pub(crate) fn open<'b>(
    bytes: &'b [u8],
    magic: &[u8; 8],
    version: u32,
    what: &str,
) -> Result<R<'b>, String> {
    if bytes.len() < 20 || &bytes[..8] != magic {
        return Err(format!("checkpoint: not a {what} checkpoint"));
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        return Err("checkpoint: checksum mismatch (damaged file)".into());
    }
    let mut r = R(body, 8);
    let v = u32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes"));
    if v != version {
        return Err(format!(
            "checkpoint: format version {v}, this build reads {version}"
        ));
    }
    Ok(r)
}

impl R<'_> {
    pub(crate) fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let b = self
            .0
            .get(self.1..self.1 + n)
            .ok_or("checkpoint: truncated")?;
        self.1 += n;
        Ok(b)
    }
    pub(crate) fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub(crate) fn f(&mut self) -> Result<Real, String> {
        Ok(Real::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub(crate) fn m(&mut self) -> Result<Mat2, String> {
        let mut m = Mat2::zeros();
        for v in m.iter_mut() {
            *v = self.f()?;
        }
        Ok(m)
    }
    pub(crate) fn bytes(&mut self) -> Result<&[u8], String> {
        let n = self.u64()? as usize;
        self.take(n)
    }
    fn report(&mut self) -> Result<CompactionReport, String> {
        Ok(CompactionReport {
            steps: self.u64()?,
            pressure: self.f()?,
            void_ratio: self.f()?,
            unbalanced_ratio: self.f()?,
            coordination: self.f()?,
            converged: self.u64()? != 0,
        })
    }
}

/// The checkpoint of a run of `sf` part-way through its loading.
pub fn encode(sf: &SceneFile, l: &Loading) -> Result<Vec<u8>, String> {
    let mut scene = vec![0u8; l.scene.checkpoint_size()];
    l.scene
        .write_checkpoint(&mut scene)
        .map_err(|e| format!("checkpoint: {}", e.as_str()))?;
    let mut w = begin(MAGIC, VERSION);
    w.bytes(code_version().as_bytes());
    w.bytes(identity(sf).as_bytes());
    w.bytes(&scene);
    w.m(&l.run.h0);
    w.f(l.run.sigma11);
    w.f(l.run.p0);
    w.u64(l.run.done);
    for v in [l.dt, l.dt_critical, l.d50] {
        w.f(v);
    }
    w.report(&l.compacted);
    w.report(&l.held);
    w.u64(l.steps);
    w.u64(l.series.len() as u64);
    for r in &l.series {
        w.u64(r.index);
        for v in [r.strain_vertical, r.strain_horizontal, r.strain_volumetric] {
            w.f(v);
        }
        w.m(&r.stress);
        w.u64(r.steps);
        for v in [
            r.unbalanced_ratio,
            r.coordination,
            r.kinetic_energy,
            r.lateral_error,
        ] {
            w.f(v);
        }
        w.u64(r.converged as u64);
    }
    w.u64(l.snapshot_lines.len() as u64);
    for s in &l.snapshot_lines {
        w.bytes(s.as_bytes());
    }
    Ok(seal(w))
}

/// Reads a checkpoint of a run of `sf` into `scene` (a fresh scene of
/// `sf`) and the loading's progress. A checkpoint of other code or of
/// another scene file is refused with the differing field named, and the
/// progress it claims is checked against the loading program.
pub fn decode(
    sf: &SceneFile,
    bytes: &[u8],
    mut scene: Scene<'static>,
    program: Biaxial,
) -> Result<Loading, String> {
    let mut r = open(bytes, MAGIC, VERSION, "dem2d run")?;
    let text = |b: &[u8]| String::from_utf8(b.to_vec()).map_err(|_| "checkpoint: bad text");
    let code = text(r.bytes()?)?;
    let made_for = text(r.bytes()?)?;
    check_origin(&code, &made_for, &identity(sf))?;
    scene.restore_checkpoint(r.bytes()?).map_err(|e| {
        format!(
            "checkpoint: the scene does not match the scene file ({})",
            e.as_str()
        )
    })?;
    let run = BiaxialRun {
        program,
        h0: r.m()?,
        sigma11: r.f()?,
        p0: r.f()?,
        done: r.u64()?,
    };
    let (dt, dt_critical, d50) = (r.f()?, r.f()?, r.f()?);
    let compacted = r.report()?;
    let held = r.report()?;
    let steps = r.u64()?;
    let n = r.u64()? as usize;
    let mut series = Vec::with_capacity(n.min(1 << 20));
    for _ in 0..n {
        series.push(IncrementRecord {
            index: r.u64()?,
            strain_vertical: r.f()?,
            strain_horizontal: r.f()?,
            strain_volumetric: r.f()?,
            stress: r.m()?,
            steps: r.u64()?,
            unbalanced_ratio: r.f()?,
            coordination: r.f()?,
            kinetic_energy: r.f()?,
            lateral_error: r.f()?,
            converged: r.u64()? != 0,
        });
    }
    let n = r.u64()? as usize;
    let mut snapshot_lines = Vec::new();
    for _ in 0..n {
        snapshot_lines
            .push(String::from_utf8(r.bytes()?.to_vec()).map_err(|_| "checkpoint: bad text")?);
    }
    let total = (sf.loading.final_strain / sf.loading.increment).round() as u64;
    if run.done > total || series.len() as u64 != run.done + 1 || steps < run.done {
        return Err(format!(
            "checkpoint: {} increments done, {} recorded, {steps} steps: not a run of {total} increments",
            run.done,
            series.len()
        ));
    }
    let positive = [dt, dt_critical, d50]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0);
    let finite = [run.sigma11, run.p0]
        .iter()
        .chain(run.h0.iter())
        .all(|v| v.is_finite());
    if !(positive && finite) {
        return Err("checkpoint: a time step, size, stress or cell is not finite".into());
    }
    Ok(Loading {
        scene,
        run,
        dt,
        dt_critical,
        d50,
        compacted,
        held,
        series,
        snapshot_lines,
        steps,
    })
}
