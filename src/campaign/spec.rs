//! A campaign's specification: robots, objects, methods, seeds, scenes and
//! named variants (each a list of `--set` values), the presets of the
//! paper's experiments, and the run list it expands to.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::episode::Method;
use crate::error::{Error, Result};
use crate::sim::objects::BUILTIN;

/// What a campaign runs: every combination of its lists, per variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CampaignSpec {
    /// `wheeled`, `legged`.
    pub robots: Vec<String>,
    /// Object sources: `builtin` (every built-in), `builtin:chair,table`,
    /// `library` (the 114 library objects: two per category),
    /// `library:chair,car` (those categories' two), a library name
    /// `category/N`, `dir:PATH` (every mesh file under PATH), `shapenet:PATH`
    /// (a ShapeNetCore v2 or v1 folder), a built-in name or a mesh path.
    pub objects: Vec<String>,
    /// Which models of `shapenet:` sources: `all`, or `authors` (the paper's
    /// published 57, one per category; the missing ones are named).
    pub list: String,
    /// Method names (`focus`, `no_path`, `sampling`, `only_focus`,
    /// `only_visibility`), or `python:MODULE:NAME`: a Python method (a
    /// `focusnbv.Policy` or a focus policy), run by `python -m focusnbv
    /// episode` with the interpreter `$FOCUSNBV_PYTHON` (default `python3`).
    pub methods: Vec<String>,
    /// Episode seeds.
    pub seeds: Vec<u64>,
    /// `free`, `cluttered`, `cluttered:N` (seeded layouts) or scene files.
    pub scenes: Vec<String>,
    /// `--set` values for every run.
    pub sets: Vec<String>,
    /// Named variants: each a list of `--set` values on top of `sets`.
    pub variants: BTreeMap<String, Vec<String>>,
    /// `paper` or `authors` (see `focusnbv config --profile`).
    pub profile: String,
    /// What each episode logs: `light` (transforms, robot, focus points,
    /// views, metrics: no depth images or clouds), `full`, or `none` (no MCAP).
    pub log: String,
}

/// The field of an "unknown field `X`" message when X is an episode
/// setting's top-level key (what `focusnbv config` prints).
fn episode_setting(message: &str) -> Option<String> {
    let key = message.strip_prefix("unknown field `")?.split('`').next()?;
    let defaults = toml::Value::try_from(crate::episode::EpisodeConfig::default()).ok()?;
    defaults.as_table()?.contains_key(key).then(|| key.to_string())
}

impl Default for CampaignSpec {
    fn default() -> Self {
        Self {
            robots: vec!["wheeled".into()],
            // the paper's set: 114 objects, two per category
            objects: vec!["library".into()],
            list: "all".into(),
            methods: vec!["focus".into(), "no_path".into(), "sampling".into()],
            seeds: vec![0],
            scenes: vec!["free".into()],
            sets: vec![],
            variants: BTreeMap::from([("default".to_string(), vec![])]),
            profile: "paper".into(),
            log: "light".into(),
        }
    }
}

/// The presets: the paper's experiments on the objects at hand.
pub const PRESETS: [&str; 5] = ["table2", "table3", "table4", "table5", "legged"];

/// Square pixels: the image size whose FoV is `h` x `v` deg at 640 pixels wide.
fn fov_sets(h_deg: f64, v_deg: f64) -> Vec<String> {
    let aspect = (h_deg.to_radians() / 2.0).tan() / (v_deg.to_radians() / 2.0).tan();
    let height = (640.0 / aspect).round() as u32;
    vec![format!("camera.vfov_deg={v_deg}"), "camera.width=640".into(), format!("camera.height={height}")]
}

impl CampaignSpec {
    /// A preset by name: Table II (three methods), Table III (FoV 60 x 48 and
    /// 45 x 36 deg, resolution 0.12 m), Table IV (the ablations), Table V
    /// (free and cluttered), and the legged robot (the Unitree B1 + Z1).
    pub fn preset(name: &str) -> Result<Self> {
        let mut s = Self::default();
        match name {
            "table2" => {}
            "table3" => {
                s.variants = BTreeMap::from([
                    ("default".to_string(), vec![]),
                    ("fov60x48".to_string(), fov_sets(60.0, 48.0)),
                    ("fov45x36".to_string(), fov_sets(45.0, 36.0)),
                    // the paper: 0.12 m only for the focus point and the
                    // sampling method's views; map and metrics at 0.03 m
                    ("res0.12".to_string(), vec!["map.planning_resolution_m=0.12".to_string()]),
                ]);
            }
            "table4" => {
                // focus and no_path come from Table II's campaign, and only_focus
                // moves exactly as no_path (the focus point is computed but
                // constrains nothing: tests/episode.rs); the report reads both
                // folders (`report results/table2 results/table4`)
                s.methods = vec!["only_visibility".into()];
            }
            "table5" => {
                // the paper: 20 objects, the proposed method, with and without obstacles
                // (it does not say which 20: instance 0 of 20 categories spread over the list)
                s.methods = vec!["focus".into()];
                let cats = crate::sim::procedural::category_names();
                s.objects = (0..20).map(|k| format!("{}/0", cats[k * cats.len() / 20])).collect();
                s.scenes = vec!["free".into(), "cluttered".into()];
            }
            "legged" => {
                // ours (the paper has no legged table): the Table V objects,
                // focus and no_path, free and cluttered, on the paper's B1 + Z1
                s = Self::preset("table5")?;
                s.robots = vec!["b1_z1".into()];
                s.methods = vec!["focus".into(), "no_path".into()];
            }
            _ => return Err(Error::Input(format!("unknown preset '{name}': expected one of {}", PRESETS.join(", ")))),
        }
        Ok(s)
    }

    /// Reads a spec file (unknown keys are errors naming the file).
    pub fn load(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).map_err(|e| Error::input_file(path, format!("cannot read the spec: {e}")))?;
        toml::from_str(&text).map_err(|e| {
            let mut msg = format!("invalid campaign spec: {e}");
            if let Some(key) = episode_setting(e.message()) {
                msg += &format!(
                    "`{key}` is an episode setting, not a campaign field: give it in `sets` \
                     (e.g. sets = [\"{key}=...\"]), or in a variant's list"
                );
            }
            Error::input_file(path, msg)
        })
    }

    /// [`CampaignSpec::load`], then [`CampaignSpec::resolve_with_notes`]: a
    /// name or value the spec file holds that is wrong is an error of the file.
    pub fn load_resolved(path: &Path) -> Result<(Self, Vec<String>)> {
        Self::load(path)?.resolve_with_notes().map_err(|e| {
            if e.is_input() {
                Error::input_file(path, e.to_string())
            } else {
                e
            }
        })
    }

    /// The spec as TOML.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| Error::Runtime(format!("serialising the spec: {e}")))
    }

    /// Checks every name and expands the object sources into objects (built-in
    /// names and absolute mesh paths): the spec a campaign folder keeps.
    pub fn resolve(&self) -> Result<Self> {
        self.resolve_with_notes().map(|r| r.0)
    }

    /// As [`CampaignSpec::resolve`], with what the reader should know (the
    /// authors' objects missing from a ShapeNet folder).
    pub fn resolve_with_notes(&self) -> Result<(Self, Vec<String>)> {
        let mut notes = vec![];
        let mut r = self.clone();
        if !["all", "authors"].contains(&r.list.as_str()) {
            return Err(Error::Input(format!("list '{}': expected all or authors", r.list)));
        }
        for robot in &r.robots {
            crate::robot::RobotSpec::load(robot)?;
        }
        for m in &r.methods {
            if python_method(m).is_none() {
                Method::parse(m).map_err(|e| {
                    Error::Input(format!("{e}, or python:MODULE:NAME (a Python method: docs/python.md)"))
                })?;
            }
        }
        if !["paper", "authors"].contains(&r.profile.as_str()) {
            return Err(Error::Input(format!("profile '{}': expected paper or authors", r.profile)));
        }
        if !["light", "full", "none"].contains(&r.log.as_str()) {
            return Err(Error::Input(format!("log '{}': expected light, full or none", r.log)));
        }
        for (k, v) in [
            ("robots", r.robots.len()),
            ("objects", r.objects.len()),
            ("methods", r.methods.len()),
            ("seeds", r.seeds.len()),
            ("scenes", r.scenes.len()),
            ("variants", r.variants.len()),
        ] {
            if v == 0 {
                return Err(Error::Input(format!("campaign spec: '{k}' is empty")));
            }
        }
        for name in r.variants.keys() {
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c)) {
                return Err(Error::Input(format!("variant '{name}': use letters, digits, '.', '_' and '-' only")));
            }
        }
        let mut objects = vec![];
        for src in &self.objects {
            for o in expand_objects(src, &self.list, &mut notes)? {
                if !objects.contains(&o) {
                    objects.push(o);
                }
            }
        }
        r.objects = objects;
        for s in r.scenes.iter_mut() {
            if crate::sim::scene::is_builtin(s) || s.starts_with("cluttered:") {
                crate::sim::scene::load_obstacles(s)?;
            } else {
                // absolute: the campaign resumes from any folder
                let p = std::path::absolute(&*s).map_err(|e| Error::io(&*s, e))?.to_string_lossy().into_owned();
                crate::sim::scene::load_obstacles(&p)?;
                *s = p;
            }
        }
        // two robots, objects or scenes of one name would share a run folder
        for (what, list) in [("robots", &r.robots), ("objects", &r.objects), ("scenes", &r.scenes)] {
            let mut seen: BTreeMap<String, &String> = BTreeMap::new();
            for o in list {
                if let Some(other) = seen.insert(label(o), o) {
                    return Err(Error::Input(format!(
                        "{what} '{other}' and '{o}' would share the run folder '{}': rename one of them",
                        label(o)
                    )));
                }
            }
        }
        // a method's run folder is its name, a seed's its number
        let seeds: Vec<String> = r.seeds.iter().map(u64::to_string).collect();
        for (what, list) in [("methods", &r.methods), ("seeds", &seeds)] {
            if let Some((i, m)) = list.iter().enumerate().find(|(i, m)| list[..*i].contains(m)) {
                return Err(Error::Input(format!(
                    "campaign spec: '{what}' lists {m} twice (entries {} and {}): its runs would share a run folder",
                    list.iter().position(|x| x == m).unwrap_or(0) + 1,
                    i + 1
                )));
            }
        }
        // every --set must parse and validate, with the profile and for each robot
        let profile = crate::episode::config::Profile::parse(&r.profile)?;
        for sets in r.variants.values() {
            let all = [self.log_sets(), r.sets.clone(), sets.clone()].concat();
            for robot in &r.robots {
                let spec = crate::robot::RobotSpec::load(robot)?;
                crate::episode::LoadedConfig::load_profile(profile, None, &all)?.for_robot(&spec)?;
            }
        }
        Ok((r, notes))
    }

    /// The `--set` values of the log level (before the spec's and variant's own).
    pub fn log_sets(&self) -> Vec<String> {
        match self.log.as_str() {
            "light" => vec!["log.depth_images=false".into(), "log.clouds=false".into(), "log.overview=\"off\"".into()],
            "none" => vec!["log.mcap=false".into(), "log.overview=\"off\"".into()],
            _ => vec![],
        }
    }

    /// Every run, in a fixed order (variant, robot, scene, object, method, seed).
    pub fn runs(&self) -> Vec<Run> {
        let mut out = vec![];
        for variant in self.variants.keys() {
            for robot in &self.robots {
                for scene in &self.scenes {
                    for object in &self.objects {
                        for method in &self.methods {
                            for &seed in &self.seeds {
                                out.push(Run {
                                    index: out.len(),
                                    variant: variant.clone(),
                                    robot: robot.clone(),
                                    scene: scene.clone(),
                                    object: object.clone(),
                                    method: method.clone(),
                                    seed,
                                });
                            }
                        }
                    }
                }
            }
        }
        out
    }

    /// The top-level keys whose values differ from `other`'s.
    pub fn differences(&self, other: &Self) -> Vec<String> {
        let (a, b) = (toml::Value::try_from(self).ok(), toml::Value::try_from(other).ok());
        let (Some(toml::Value::Table(a)), Some(toml::Value::Table(b))) = (a, b) else { return vec!["?".into()] };
        let mut keys: Vec<String> = a.keys().chain(b.keys()).cloned().collect();
        keys.sort();
        keys.dedup();
        keys.into_iter().filter(|k| a.get(k) != b.get(k)).collect()
    }
}

/// One episode of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Position in the run list (`campaign run DIR --index I`).
    pub index: usize,
    /// The variant's name (its `--set` values are in the spec).
    pub variant: String,
    /// `wheeled` or `legged`.
    pub robot: String,
    /// `free`, `cluttered`, `cluttered:N` or a scene file.
    pub scene: String,
    /// A built-in name, a library name `category/N` or an absolute mesh path.
    pub object: String,
    /// The method's name.
    pub method: String,
    /// The episode's seed.
    pub seed: u64,
}

/// A name safe as one folder: path separators and odd characters become '-'.
fn folder_name(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '-' }).collect()
}

/// An object's or a scene's short name: a built-in's name, a ShapeNet
/// model's `category-model_id`, a file's stem.
pub fn label(s: &str) -> String {
    let p = Path::new(s);
    if let Some(name) = crate::sim::shapenet::model_name(p) {
        return folder_name(&name);
    }
    if p.extension().is_some() {
        folder_name(&p.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default())
    } else {
        folder_name(s)
    }
}

impl Run {
    /// `runs/<variant>/<robot>/<scene>/<object>/<method>/seed-<s>` under the
    /// campaign folder (a robot given as a description file by its file's stem).
    pub fn dir(&self, root: &Path) -> PathBuf {
        root.join("runs")
            .join(&self.variant)
            .join(label(&self.robot))
            .join(label(&self.scene))
            .join(label(&self.object))
            .join(&self.method)
            .join(format!("seed-{}", self.seed))
    }

    /// A short name for progress lines.
    pub fn short(&self) -> String {
        format!(
            "{}/{}/{}/{}/{}",
            self.variant,
            label(&self.robot),
            label(&self.scene),
            label(&self.object),
            self.method
        )
    }

    /// The `focusnbv episode` arguments of this run.
    pub fn episode_args(&self, spec: &CampaignSpec, out: &Path) -> Vec<String> {
        let mut a: Vec<String> = [
            "episode",
            "--robot",
            &self.robot,
            "--object",
            &self.object,
            "--method",
            &self.method,
            "--scene",
            &self.scene,
            "--profile",
            &spec.profile,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        a.extend(["--seed".to_string(), self.seed.to_string()]);
        let variant = spec.variants.get(&self.variant).cloned().unwrap_or_default();
        // the log level first: a spec's or variant's own `log.` sets win
        // (a light campaign that asks for the overview camera gets it)
        for s in spec.log_sets().iter().chain(&spec.sets).chain(&variant) {
            a.extend(["--set".to_string(), s.clone()]);
        }
        a.extend(["--out".to_string(), out.to_string_lossy().into_owned()]);
        a
    }
}

/// The module and name of a Python method `python:MODULE:NAME` (MODULE a
/// dotted module path, NAME a dotted attribute in it); None for any other name.
pub fn python_method(name: &str) -> Option<(&str, &str)> {
    let rest = name.strip_prefix("python:")?;
    let (module, attr) = rest.split_once(':')?;
    let dotted = |s: &str| {
        !s.is_empty()
            && s.split('.').all(|p| {
                p.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
                    && p.chars().all(|c| c.is_alphanumeric() || c == '_')
            })
    };
    (dotted(module) && dotted(attr)).then_some((module, attr))
}

/// The objects of one source (`list`: which ShapeNet models; notes get the missing ones).
fn expand_objects(src: &str, list: &str, notes: &mut Vec<String>) -> Result<Vec<String>> {
    if src == "builtin" {
        return Ok(BUILTIN.iter().map(|s| s.to_string()).collect());
    }
    if let Some(names) = src.strip_prefix("builtin:") {
        return builtins(src, names);
    }
    if src == "library" {
        return Ok(crate::sim::procedural::library_names());
    }
    if let Some(categories) = src.strip_prefix("library:") {
        return library_categories(src, categories);
    }
    // a library name unless it is a mesh file or an existing path (`chair/model.obj`)
    let p = Path::new(src);
    if !crate::sim::mesh_io::is_mesh_file(p) && !p.exists() && crate::sim::procedural::generate(src)?.is_some() {
        return Ok(vec![src.to_string()]);
    }
    if let Some(dir) = src.strip_prefix("dir:") {
        return meshes_under(dir);
    }
    if let Some(dir) = src.strip_prefix("shapenet:") {
        return shapenet_models(dir, list, notes);
    }
    if BUILTIN.contains(&src) {
        return Ok(vec![src.to_string()]);
    }
    if p.is_file() {
        let abs = std::path::absolute(p).map_err(|e| Error::io(p, e))?;
        return Ok(vec![abs.to_string_lossy().into_owned()]);
    }
    Err(Error::Input(format!(
        "objects '{src}': expected builtin, builtin:NAME,..., library, library:CATEGORY,..., CATEGORY/N, dir:PATH, \
         shapenet:PATH, a built-in name or a mesh file"
    )))
}

/// `builtin:chair,table`: those built-ins.
fn builtins(src: &str, list: &str) -> Result<Vec<String>> {
    let names: Vec<String> = list.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
    for n in &names {
        if !BUILTIN.contains(&n.as_str()) {
            return Err(Error::Input(format!(
                "objects '{src}': '{n}' is not a built-in (expected {})",
                BUILTIN.join(", ")
            )));
        }
    }
    Ok(names)
}

/// `library:chair,car`: those categories' objects.
fn library_categories(src: &str, list: &str) -> Result<Vec<String>> {
    let mut names = vec![];
    for c in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        if c == "builtin" {
            return Err(Error::Input(format!(
                "objects '{src}': library: takes library categories; the built-ins are the source builtin"
            )));
        }
        names.extend(crate::sim::objects::names(Some(c)).map_err(|e| Error::Input(format!("objects '{src}': {e}")))?);
    }
    Ok(names)
}

/// `dir:PATH`: every mesh file under it, sorted, as absolute paths.
fn meshes_under(dir: &str) -> Result<Vec<String>> {
    let root = std::path::absolute(dir).map_err(|e| Error::io(dir, e))?;
    let mut found = vec![];
    let is_mesh = |p: &Path| crate::sim::mesh_io::is_mesh_file(p);
    crate::util::files_under(&root, &is_mesh, &mut found)?;
    if found.is_empty() {
        return Err(Error::input_file(
            &root,
            format!("no mesh files ({}) under it", crate::sim::mesh_io::FORMATS.join(", ")),
        ));
    }
    found.sort();
    Ok(found.into_iter().map(|p| p.to_string_lossy().into_owned()).collect())
}

/// `shapenet:PATH`: its models (`list = "authors"`: the paper's, the
/// missing ones in `notes`).
fn shapenet_models(dir: &str, list: &str, notes: &mut Vec<String>) -> Result<Vec<String>> {
    let root = std::path::absolute(dir).map_err(|e| Error::io(dir, e))?;
    let models = if list == "authors" {
        let (found, missing) = crate::sim::shapenet::authors(&root)?;
        if !missing.is_empty() {
            notes.push(format!(
                "{} of the authors' {} objects are not in {}: {}",
                missing.len(),
                missing.len() + found.len(),
                root.display(),
                missing.join(", ")
            ));
        }
        if found.is_empty() {
            return Err(Error::input_file(&root, "none of the authors' objects is in it"));
        }
        found
    } else {
        crate::sim::shapenet::scan(&root)?
    };
    Ok(models.into_iter().map(|(_, p)| p.to_string_lossy().into_owned()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The specs in `scripts/` that the docs quote resolve, with the run
    /// counts the docs give them (they are run from the repository root).
    #[test]
    fn the_repositorys_campaign_specs_resolve_to_their_stated_runs() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let specs = [
            ("sensitivity.toml", 80),
            ("table3_subset.toml", 180),
            ("table3.toml", 3 * 114 * 3),
            ("table3_dth.toml", 114),
            ("table5_paths.toml", 20),
            ("table5_corridor.toml", 20),
        ];
        for (file, runs) in specs {
            let (spec, _) = CampaignSpec::load_resolved(&root.join("scripts").join(file)).unwrap();
            assert_eq!(spec.runs().len(), runs, "{file}");
        }
        // the layout checks' obstacles are low (under the camera) and stand on the
        // chords between views (between the forbidden cylinder, 1 m, and the
        // views' ring, 3 m) or in the corridor the bases travel (3.3-3.5 m)
        for (file, n, inner, outer, top) in
            [("clutter_paths.toml", 6, 1.5, 2.6, 0.45), ("clutter_corridor.toml", 4, 3.25, 3.65, 0.25)]
        {
            let obstacles =
                crate::sim::scene::load_obstacles(&root.join("scripts").join(file).to_string_lossy()).unwrap();
            assert_eq!(obstacles.len(), n, "{file}");
            for o in &obstacles {
                let crate::sim::scene::Obstacle::Cylinder { center_xy, radius, height } = o else { panic!("{o:?}") };
                let r = center_xy[0].hypot(center_xy[1]);
                assert!(r - radius > inner && r + radius < outer && *height < top, "{file}: {o:?}");
            }
        }
    }

    #[test]
    fn library_sources_expand_to_names_and_run_folders() {
        let spec = CampaignSpec {
            objects: vec!["library:chair,car".into(), "lamp/7".into(), "builtin:table".into()],
            ..Default::default()
        };
        let r = spec.resolve().unwrap();
        assert_eq!(r.objects, ["chair/0", "chair/1", "car/0", "car/1", "lamp/7", "table"]);
        assert_eq!(label("chair/1"), "chair-1");
        let all = CampaignSpec { objects: vec!["library".into()], ..Default::default() }.resolve().unwrap();
        assert_eq!(all.objects.len(), 114);
        let bad = CampaignSpec { objects: vec!["library:chair,spaceship".into()], ..Default::default() };
        let e = bad.resolve().unwrap_err().to_string();
        assert!(e.contains("spaceship") && e.contains("airplane"), "{e}");
    }

    #[test]
    fn presets_resolve_and_expand_to_their_run_counts() {
        let n = |p: &str| CampaignSpec::preset(p).unwrap().resolve().unwrap().runs().len();
        // Table II: 114 objects x 3 methods = 342 episodes, as the paper's
        assert_eq!(n("table2"), 114 * 3);
        assert_eq!(n("table3"), 4 * 114 * 3);
        assert_eq!(n("table4"), 114);
        assert_eq!(n("table5"), 2 * 20);
        assert_eq!(n("legged"), 20 * 2 * 2);
        assert!(CampaignSpec::preset("table9").unwrap_err().to_string().contains("table2"));
    }

    /// Every campaign spec in `scripts/` loads and resolves (its `--set`
    /// values validate for its robots); the noise campaign is its 180 runs.
    #[test]
    fn the_scripts_campaign_specs_resolve() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts");
        let mut specs = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            if path.extension().is_some_and(|e| e == "toml") && text.lines().any(|l| l.starts_with("methods")) {
                let (spec, _) =
                    CampaignSpec::load_resolved(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                if path.ends_with("noise.toml") {
                    assert_eq!(spec.runs().len(), 20 * 3 * 3);
                }
                specs += 1;
            }
        }
        assert!(specs >= 8, "{specs} specs");
    }

    #[test]
    fn fov_variants_give_the_requested_angles_with_square_pixels() {
        for (h, v) in [(60.0, 48.0), (45.0, 36.0)] {
            let sets = fov_sets(h, v);
            let c = crate::episode::LoadedConfig::load(None, &sets).unwrap().config.camera;
            assert!((c.hfov_deg() - h).abs() < 0.1, "{h}: {}", c.hfov_deg());
            assert_eq!(c.vfov_deg, v);
        }
    }

    #[test]
    fn runs_have_distinct_folders_and_bad_names_are_input_errors() {
        let spec = CampaignSpec { seeds: vec![0, 1], ..CampaignSpec::preset("table5").unwrap() }.resolve().unwrap();
        let runs = spec.runs();
        let mut dirs: Vec<PathBuf> = runs.iter().map(|r| r.dir(Path::new("/c"))).collect();
        dirs.sort();
        dirs.dedup();
        assert_eq!(dirs.len(), runs.len());
        assert!(runs.iter().enumerate().all(|(i, r)| r.index == i));
        let args = runs[0].episode_args(&spec, Path::new("/c/x"));
        assert!(args.windows(2).any(|w| w[0] == "--set" && w[1] == "log.clouds=false"), "{args:?}");
        for bad in [
            CampaignSpec { robots: vec!["hexapod".into()], ..Default::default() },
            CampaignSpec { methods: vec!["teleport".into()], ..Default::default() },
            CampaignSpec { methods: vec!["python:my policies:greedy".into()], ..Default::default() },
            CampaignSpec { methods: vec!["python:policies".into()], ..Default::default() },
            CampaignSpec { objects: vec!["builtin:chair,sofa".into()], ..Default::default() },
            CampaignSpec { sets: vec!["map.resolution_m=-1".into()], ..Default::default() },
            CampaignSpec { seeds: vec![], ..Default::default() },
            CampaignSpec { log: "verbose".into(), ..Default::default() },
        ] {
            assert!(bad.resolve().unwrap_err().is_input());
        }
        // entries that would share a run folder, each named in the error
        for (bad, want) in [
            (CampaignSpec { seeds: vec![0, 1, 0], ..Default::default() }, "'seeds' lists 0 twice"),
            (
                CampaignSpec { methods: vec!["focus".into(), "focus".into()], ..Default::default() },
                "'methods' lists focus",
            ),
            (
                CampaignSpec {
                    robots: vec!["wheeled".into(), "models/robots/wheeled.toml".into()],
                    ..Default::default()
                },
                "robots 'wheeled' and 'models/robots/wheeled.toml'",
            ),
        ] {
            let e = bad.resolve().unwrap_err();
            assert!(e.is_input() && e.to_string().contains(want), "{e}");
        }
        assert_eq!(python_method("python:my_pkg.policies:Greedy.plan"), Some(("my_pkg.policies", "Greedy.plan")));
        for bad in ["python::greedy", "python:pkg:", "python:1pkg:f", "python:pkg:f:g", "focus"] {
            assert_eq!(python_method(bad), None, "{bad}");
        }
        let spec = CampaignSpec { methods: vec!["python:policies:greedy".into()], ..Default::default() };
        assert_eq!(spec.resolve().unwrap().runs()[0].method, "python:policies:greedy");
    }

    /// A light log turns the overview camera off unless the spec asks for it.
    #[test]
    fn a_light_campaign_gets_the_overview_camera_when_its_sets_ask() {
        let overview = |sets: Vec<String>| {
            let spec = CampaignSpec { sets, log: "light".into(), ..CampaignSpec::default() }.resolve().unwrap();
            let args = spec.runs()[0].episode_args(&spec, Path::new("/tmp/x"));
            let sets: Vec<String> = args.windows(2).filter(|w| w[0] == "--set").map(|w| w[1].clone()).collect();
            let c = crate::episode::LoadedConfig::load(None, &sets).unwrap().config;
            (c.log.overview, c.log.depth_images)
        };
        use crate::sim::overview::OverviewMode;
        assert_eq!(overview(vec![]), (OverviewMode::Off, false));
        assert_eq!(overview(vec!["log.overview=\"follow\"".into()]), (OverviewMode::Follow, false));
    }

    #[test]
    fn differences_name_the_changed_keys() {
        let a = CampaignSpec::default();
        let b = CampaignSpec { seeds: vec![0, 1], methods: vec!["focus".into()], ..Default::default() };
        assert_eq!(a.differences(&b), ["methods", "seeds"]);
        assert!(a.differences(&a).is_empty());
    }
}
