//! ShapeNetCore folders: `DIR/<synset>/<model_id>/models/model_normalized.obj`
//! (v2) or `DIR/<synset>/<model_id>/model.obj` (v1), named `category/model_id`
//! through the synset table of the paper's authors' object list (carried in
//! `models/authors_objects.txt`: one object per category, 57 categories).

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The authors' published objects: `synset model_id category` per line.
pub const AUTHORS_LIST: &str = include_str!("../../models/authors_objects.txt");

/// One line of the authors' list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ListedModel {
    /// ShapeNet synset id (8 digits).
    pub synset: String,
    /// The model's id in its synset folder.
    pub model_id: String,
    /// The category's name.
    pub category: String,
}

/// The authors' list, parsed.
pub fn authors_list() -> Vec<ListedModel> {
    AUTHORS_LIST
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            Some(ListedModel {
                synset: it.next()?.to_string(),
                model_id: it.next()?.to_string(),
                category: it.next()?.to_string(),
            })
        })
        .collect()
}

/// The category of a synset (None when the table does not have it).
pub fn category(synset: &str) -> Option<String> {
    authors_list().into_iter().find(|m| m.synset == synset).map(|m| m.category)
}

fn is_synset(s: &str) -> bool {
    s.len() == 8 && s.chars().all(|c| c.is_ascii_digit())
}

/// `category/model_id` of a mesh in a ShapeNet layout (v2 or v1), None for
/// any other path. An unknown synset keeps its id as the category.
pub fn model_name(path: &Path) -> Option<String> {
    let file = path.file_name()?.to_str()?;
    let model_dir = match file {
        "model_normalized.obj" => {
            let models = path.parent()?;
            (models.file_name()? == "models").then_some(models.parent()?)?
        }
        "model.obj" => path.parent()?,
        _ => return None,
    };
    let model_id = model_dir.file_name()?.to_str()?;
    let synset = model_dir.parent()?.file_name()?.to_str()?;
    if !is_synset(synset) {
        return None;
    }
    Some(format!("{}/{model_id}", category(synset).unwrap_or_else(|| synset.to_string())))
}

/// The mesh of a model folder: v2's `models/model_normalized.obj`, else v1's `model.obj`.
fn mesh_of(model_dir: &Path) -> Option<PathBuf> {
    [model_dir.join("models/model_normalized.obj"), model_dir.join("model.obj")].into_iter().find(|p| p.is_file())
}

/// Models by name: (`category/model_id`, mesh path).
pub type Models = Vec<(String, PathBuf)>;

/// Every model under a ShapeNetCore root, sorted by name.
pub fn scan(root: &Path) -> Result<Models> {
    let mut out = vec![];
    let entries = std::fs::read_dir(root).map_err(|e| Error::io(root, e))?;
    for s in entries {
        let s = s.map_err(|e| Error::io(root, e))?.path();
        if !s.is_dir() || !s.file_name().and_then(|n| n.to_str()).is_some_and(is_synset) {
            continue;
        }
        for m in std::fs::read_dir(&s).map_err(|e| Error::io(&s, e))? {
            let m = m.map_err(|e| Error::io(&s, e))?.path();
            if let Some(mesh) = m.is_dir().then(|| mesh_of(&m)).flatten() {
                if let Some(name) = model_name(&mesh) {
                    out.push((name, mesh));
                }
            }
        }
    }
    if out.is_empty() {
        return Err(Error::input_file(
            root,
            "no ShapeNet models under it (expected <synset>/<model_id>/models/model_normalized.obj or .../model.obj)",
        ));
    }
    out.sort();
    Ok(out)
}

/// The authors' objects found under a ShapeNetCore root, and the names of
/// those that are missing.
pub fn authors(root: &Path) -> Result<(Models, Vec<String>)> {
    if !root.is_dir() {
        return Err(Error::input_file(root, "not a folder"));
    }
    let mut found = vec![];
    let mut missing = vec![];
    for m in authors_list() {
        let name = format!("{}/{}", m.category, m.model_id);
        match mesh_of(&root.join(&m.synset).join(&m.model_id)) {
            Some(p) => found.push((name, p)),
            None => missing.push(name),
        }
    }
    Ok((found, missing))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_authors_list_has_57_categories_and_names_follow_the_layout() {
        let l = authors_list();
        assert_eq!(l.len(), 57);
        let mut cats: Vec<&str> = l.iter().map(|m| m.category.as_str()).collect();
        cats.sort();
        cats.dedup();
        assert_eq!(cats.len(), 57);
        assert_eq!(category("03001627").as_deref(), Some("chair"));
        let v2 = Path::new("/d/03001627/abc/models/model_normalized.obj");
        assert_eq!(model_name(v2).as_deref(), Some("chair/abc"));
        assert_eq!(model_name(Path::new("/d/04379243/xyz/model.obj")).as_deref(), Some("table/xyz"));
        assert_eq!(model_name(Path::new("/d/99999999/q/model.obj")).as_deref(), Some("99999999/q"));
        assert_eq!(model_name(Path::new("/d/chairs/abc/model.obj")), None);
        assert_eq!(model_name(Path::new("/d/03001627/abc/mesh.obj")), None);
    }
}
