//! The folder of a results file: `run` and `simulate` create it when it is missing, and say
//! so, rather than one creating it silently and the other failing.

use std::path::Path;

use anyhow::Context;

/// Creates the folder that will hold `file` if it does not exist yet, with a line on stderr
/// naming it (a typo in a path then shows instead of vanishing into a new folder).
pub fn ensure(file: &Path) -> anyhow::Result<()> {
    let Some(folder) = file.parent().filter(|f| !f.as_os_str().is_empty()) else {
        return Ok(());
    };
    if folder.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(folder).with_context(|| {
        format!(
            "cannot create the folder {} for the results",
            folder.display()
        )
    })?;
    crate::eprintln_or_drop!(
        "qcar: created the folder {} for the results",
        folder.display()
    );
    Ok(())
}
