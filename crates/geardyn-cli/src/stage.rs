//! Output folders that cannot be used against the user, and outputs committed
//! as a set.
//!
//! Every file a command writes under an output folder `DIR` goes first into a
//! private staging folder `DIR/.geardyn-staging-<pid>-<random>` (created new,
//! mode 0700, so nothing can be planted in it), through temporary files
//! created new with a random suffix. When the command has finished without
//! error, [`commit_all`] moves the set into `DIR`: the old files of the same
//! names are removed first, then the new ones are renamed into place with every
//! `summary.json` last (its presence marks a complete set). A rename replaces a
//! symbolic link planted at a destination name; it never writes through it.
//! On an error, SIGINT or SIGTERM, [`abort_all`] removes the staging folders;
//! stale ones of dead processes are removed the next time `DIR` is used.
//! A kill -9 (no handler runs) therefore leaves `DIR`'s old set untouched
//! and at most one hidden, private staging folder with the partial files,
//! which the next run into `DIR` removes. (A kill in the short commit itself
//! can leave part of the new set beside the old; `summary.json`, removed
//! first and renamed last, is then absent: the folder claims no complete set.)
use anyhow::{Context, Result};
use std::collections::hash_map::RandomState;
use std::hash::{BuildHasher, Hasher};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

const PREFIX: &str = ".geardyn-staging-";

struct Stage {
    root: PathBuf,
    staging: PathBuf,
}

static STAGES: Mutex<Vec<Stage>> = Mutex::new(Vec::new());

/// A random 64-bit number from the OS's hash seed (no RNG dependency).
pub fn random_u64() -> u64 {
    let mut h = RandomState::new().build_hasher();
    h.write_u64(std::process::id() as u64);
    h.finish()
}

fn lock() -> std::sync::MutexGuard<'static, Vec<Stage>> {
    STAGES.lock().unwrap_or_else(|e| e.into_inner())
}

/// Registers `dir` (already created) as an output root with a fresh staging
/// folder, unless it lies inside a registered root; removes stale staging
/// folders of dead processes.
pub fn register(dir: &Path) -> Result<()> {
    let root =
        std::fs::canonicalize(dir).with_context(|| format!("output folder {}", dir.display()))?;
    let mut stages = lock();
    if stages.iter().any(|s| root.starts_with(&s.root)) {
        return Ok(());
    }
    remove_stale(&root);
    let staging = root.join(format!(
        "{PREFIX}{}-{:016x}",
        std::process::id(),
        random_u64()
    ));
    create_private_dir(&staging).with_context(|| {
        format!(
            "output folder {}: cannot create a staging folder",
            dir.display()
        )
    })?;
    stages.push(Stage { root, staging });
    Ok(())
}

fn create_private_dir(path: &Path) -> std::io::Result<()> {
    let mut b = std::fs::DirBuilder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::DirBuilderExt;
        b.mode(0o700);
    }
    b.create(path)
}

fn remove_stale(root: &Path) {
    let Ok(entries) = std::fs::read_dir(root) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(rest) = name.strip_prefix(PREFIX) else {
            continue;
        };
        let pid = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
        let alive = pid
            .is_some_and(|p| p == std::process::id() || Path::new(&format!("/proc/{p}")).exists());
        if !alive && e.file_type().map(|t| t.is_dir()).unwrap_or(false) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Where a file destined for `path` is written now: inside the staging folder
/// of the registered root that contains `path`, or `path` itself.
pub fn resolve(path: &Path) -> PathBuf {
    let abs = absolute(path);
    let stages = lock();
    for s in stages.iter() {
        if let Ok(rel) = abs.strip_prefix(&s.root) {
            return s.staging.join(rel);
        }
    }
    path.to_path_buf()
}

fn absolute(path: &Path) -> PathBuf {
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    match (std::fs::canonicalize(parent), path.file_name()) {
        (Ok(p), Some(name)) => p.join(name),
        _ => path.to_path_buf(),
    }
}

/// A new temporary file beside `target` (created new, random suffix, never an
/// existing name or link), and its path.
pub fn create_temporary(target: &Path) -> Result<(std::fs::File, PathBuf)> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let stem = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    for _ in 0..16 {
        let tmp = dir.join(format!(".{stem}.{:016x}.tmp", random_u64()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((f, tmp)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e).with_context(|| format!("cannot create {}", tmp.display())),
        }
    }
    anyhow::bail!("cannot create a temporary file beside {}", target.display())
}

/// A fresh temporary path beside `target` with extension `extension`, for
/// writers that open the file themselves (the PNG encoder); the name is
/// reserved by creating it new.
pub fn temporary_path(target: &Path, extension: &str) -> Result<PathBuf> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let stem = target
        .file_stem()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    for _ in 0..16 {
        let tmp = dir.join(format!(".{stem}.{:016x}.{extension}", random_u64()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(_) => return Ok(tmp),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e).with_context(|| format!("cannot create {}", tmp.display())),
        }
    }
    anyhow::bail!("cannot create a temporary file beside {}", target.display())
}

fn staged_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let t = e.file_type()?;
        if t.is_dir() {
            staged_files(&e.path(), out)?;
        } else if t.is_file() {
            out.push(e.path());
        }
    }
    Ok(())
}

/// Adds `report.html` to a staged set that has none ([`crate::html::folder_report`]).
fn write_folder_report(s: &Stage) -> Result<()> {
    let target = s.staging.join("report.html");
    if target.exists() {
        return Ok(());
    }
    let title = format!(
        "geardyn: {}",
        s.root
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default()
    );
    let Some(html) = crate::html::folder_report(&s.staging, &title)? else {
        return Ok(());
    };
    let (mut f, tmp) = create_temporary(&target)?;
    use std::io::Write;
    let written = f
        .write_all(html.as_bytes())
        .with_context(|| format!("cannot write {}", s.root.join("report.html").display()));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, &target).with_context(|| format!("cannot write {}", target.display()))
}

/// Moves every staged set into its output folder (see the module docs),
/// each with its `report.html`.
pub fn commit_all() -> Result<()> {
    let stages: Vec<Stage> = std::mem::take(&mut *lock());
    for s in stages {
        write_folder_report(&s)?;
        let mut files = Vec::new();
        staged_files(&s.staging, &mut files)
            .with_context(|| format!("cannot read {}", s.staging.display()))?;
        // summary.json last: its presence marks a complete set.
        files.sort_by_key(|f| {
            (
                f.file_name().is_some_and(|n| n == "summary.json"),
                f.clone(),
            )
        });
        let dest = |f: &Path| s.root.join(f.strip_prefix(&s.staging).unwrap_or(f));
        // The old summary.json goes first: from here until the new one lands
        // the folder does not claim a complete set. A rename replaces a file
        // or a planted link at the destination atomically.
        let summary = s.root.join("summary.json");
        if files.iter().any(|f| dest(f) == summary) && std::fs::symlink_metadata(&summary).is_ok() {
            std::fs::remove_file(&summary)
                .with_context(|| format!("cannot replace {}", summary.display()))?;
        }
        for f in &files {
            let d = dest(f);
            if let Some(p) = d.parent() {
                std::fs::create_dir_all(p)
                    .with_context(|| format!("cannot create {}", p.display()))?;
            }
            std::fs::rename(f, &d)
                .with_context(|| format!("cannot move {} to {}", f.display(), d.display()))?;
        }
        let _ = std::fs::remove_dir_all(&s.staging);
    }
    Ok(())
}

/// Removes every staging folder (an error, an interrupt): nothing of the run
/// reaches the output folders.
pub fn abort_all() {
    let stages: Vec<Stage> = std::mem::take(&mut *lock());
    for s in stages {
        let _ = std::fs::remove_dir_all(&s.staging);
    }
}

/// Removes the staging folders and exits 130 on SIGINT and on SIGTERM (the
/// `ctrlc` handler does not tell the two apart)
/// (the handler runs on its own thread, so it may take the lock and touch files).
pub fn install_signal_handlers() {
    let _ = ctrlc::set_handler(|| {
        abort_all();
        std::process::exit(130);
    });
}
