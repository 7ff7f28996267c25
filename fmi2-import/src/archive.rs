//! An opened `.fmu`: archive -> extracted directory -> parsed modelDescription -> loaded
//! shared library with its `fmi2*` functions resolved once -> any number of instances
//! ([`crate::FmuInstance`]; `Fmu::instantiate` lives with it in [`crate::instance`], so this
//! module does not depend on that one).
//!
//! Built from `zip`, `quick-xml` (through [`fmi2_spec::md::parse`]) and `libloading`: no
//! libclang and no C toolchain.

use crate::api::{c_text, Fmi2Api};
use crate::error::{Error, Result};
use crate::model_info::ModelInfo;
use crate::unpack::{self, Limits};
use libloading::Library;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The platform folder of this build (`binaries/<platform>/`). FMI 2.0 names win32/64,
/// linux32/64 and darwin32/64 (section 2.4 of the standard), all of them x86; for 64-bit ARM
/// it names nothing, and this build reads the FMI 3.0 platform tuple (`aarch64-linux`,
/// `aarch64-darwin`), which the FMUs of this project carry and FMPy's FMI 3.0 importer reads.
pub const PLATFORM: &str = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    "linux64"
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    "aarch64-linux"
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    "win64"
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    "darwin64"
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    "aarch64-darwin"
} else {
    "unsupported"
};

/// The other folder name of this build's platform, if it has one: the FMI 3.0 tuple of the
/// x86_64 platforms (`x86_64-linux`, `x86_64-windows`, `x86_64-darwin`), which some FMI 2.0
/// exporters use and FMPy accepts. Looked in when [`PLATFORM`]'s folder is missing.
pub const PLATFORM_ALIAS: Option<&str> = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    Some("x86_64-linux")
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    Some("x86_64-windows")
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    Some("x86_64-darwin")
} else {
    None
};

/// Whether `rel` (a path inside an FMU) lies in the binaries folder of a platform other than
/// this build's ([`PLATFORM`], [`PLATFORM_ALIAS`]): `binaries/<other>/...`.
pub fn other_platform(rel: &Path) -> bool {
    let mut parts = rel.components().map(|c| c.as_os_str());
    let (Some(top), Some(platform), Some(_)) = (parts.next(), parts.next(), parts.next()) else { return false };
    top == "binaries" && platform != PLATFORM && PLATFORM_ALIAS.is_none_or(|a| platform != a)
}

/// The platforms an archive has a shared library for: the folders `binaries/<platform>/`
/// that hold a `.dll`, `.so` or `.dylib` file, each named once, in the archive's order.
pub fn platforms_in<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
    for name in names {
        let Some(rest) = name.strip_prefix("binaries/") else { continue };
        let Some((platform, file)) = rest.split_once('/') else { continue };
        let is_library = [".dll", ".so", ".dylib"].iter().any(|x| file.ends_with(x)) && !file.contains('/');
        if is_library && !platform.is_empty() && !found.iter().any(|f| f == platform) {
            found.push(crate::clip::clip(platform).into_owned());
        }
    }
    found
}

/// The shared-library suffix of this platform.
const LIB_SUFFIX: &str = if cfg!(target_os = "windows") {
    "dll"
} else if cfg!(target_os = "macos") {
    "dylib"
} else {
    "so"
};

/// A loaded FMU: its extracted files, description and library. Instances keep it alive
/// through an `Arc`, so the library is unloaded (and the directory deleted) after the last
/// instance is freed.
pub struct Fmu {
    path: PathBuf,
    info: ModelInfo,
    api: Api,
    /// FMI 3.0: the value references of its Enumeration variables.
    enumerations: Vec<u32>,
    resource_uri: String,
    // Field order matters for drop: the library is unloaded before the directory goes.
    _library: Library,
    _dir: tempfile::TempDir,
}

/// The resolved functions of an FMU's library, by FMI version.
#[derive(Clone, Copy)]
pub enum Api {
    V2(Fmi2Api),
    /// An FMI 3.0 FMU.
    V3(crate::fmi3::Fmi3Api),
}

/// The FMI 3.0 platform tuple of this build (`x86_64-linux`, `aarch64-linux`, ...): the
/// folder an FMI 3.0 archive keeps this platform's library in.
pub const PLATFORM3: &str = match PLATFORM_ALIAS {
    Some(a) => a,
    None => PLATFORM,
};

// SAFETY: `Fmi2Api` holds plain C function pointers into `_library`, which lives as long as
// `Fmu`; the FMUs this project imports share no global state between instances (each
// `fmi2Component` of `fmi2-export` owns all it uses), and each instance is used by one thread
// at a time (`FmuInstance` is `Send`, not `Sync`).
unsafe impl Send for Fmu {}
unsafe impl Sync for Fmu {}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu").field("path", &self.path).field("model", &self.info.model_identifier).finish()
    }
}

impl Fmu {
    /// Open a `.fmu`: unzip it into a fresh temporary directory, read its modelDescription,
    /// load `binaries/<platform>/<modelIdentifier>.<so>` and resolve the fmi2 functions.
    pub fn open(path: &Path) -> Result<Arc<Fmu>> {
        let unpack_err = |reason: String| Error::Unpack { path: path.to_path_buf(), reason };
        let limits = Limits::from_env().map_err(unpack_err)?;
        let mut archive = open_zip(path)?;
        let names: Vec<String> = archive.file_names().map(str::to_string).collect();
        let xml = read_model_description(path, &mut archive, &limits)?;
        // The libraries of other platforms stay in the archive: unpacking them (two thirds of
        // this project's FMUs) would only cost time.
        let dir = unpack::unpack_except(&mut archive, "fmu", &limits, other_platform).map_err(unpack_err)?;
        let (info, enumerations) = model_info_of(path, xml)?;
        let v3 = enumerations.is_some();
        // FMI 3.0 names the folder by its platform tuple; FMI 2.0 by its own name (or, as
        // some exporters write it, the tuple).
        let (first, second) = if v3 { (PLATFORM3, None) } else { (PLATFORM, PLATFORM_ALIAS) };

        let rel_in = |platform: &str| format!("binaries/{platform}/{}.{LIB_SUFFIX}", info.model_identifier);
        // Resolved inside the unpacked folder (which holds no symbolic links: defence in depth).
        let find = |rel: &str| -> std::result::Result<Option<PathBuf>, String> {
            Ok(unpack::inside(dir.path(), Path::new(rel))?.filter(|p| p.is_file()))
        };
        let mut rel = rel_in(first);
        let mut lib_path = find(&rel).map_err(unpack_err)?;
        if let (None, Some(alias)) = (&lib_path, second) {
            if let Some(p) = find(&rel_in(alias)).map_err(unpack_err)? {
                (rel, lib_path) = (rel_in(alias), Some(p));
            }
        }
        let Some(lib_path) = lib_path else {
            let platforms = platforms_in(names.iter().map(String::as_str));
            return Err(Error::MissingBinary {
                fmu: path.to_path_buf(),
                platform: first.to_string(),
                expected: rel,
                available: if platforms.is_empty() {
                    "it has no binaries at all".into()
                } else {
                    format!("it has binaries for {} only", platforms.join(", "))
                },
            });
        };
        check_elf(&lib_path).map_err(|reason| Error::LoadLibrary {
            fmu: path.to_path_buf(),
            library: rel.clone(),
            reason,
        })?;
        // FMI 2.0 passes a file URI of the resources folder, FMI 3.0 its path (ending in a
        // separator).
        let resource_uri = if v3 {
            let mut p = dir.path().join("resources").to_string_lossy().into_owned();
            p.push(std::path::MAIN_SEPARATOR);
            p
        } else {
            file_uri(&dir.path().join("resources"))
        };
        // Loading runs its code: a child process does it first (crate::probe).
        crate::probe::before_load(path, &lib_path, &rel, &info.guid, &resource_uri, v3)?;
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted
        // code by the nature of co-simulation (the user asked to run it), and it loaded
        // and instantiated in a child process without crashing.
        let library = unsafe { Library::new(&lib_path) }.map_err(|e| Error::LoadLibrary {
            fmu: path.to_path_buf(),
            library: rel.clone(),
            reason: e.to_string(),
        })?;
        // SAFETY: an FMI 2.0 (3.0) binary by its modelDescription; the signatures are the
        // standard's. fmi2GetVersion (fmi3GetVersion) returns a static C string.
        let (api, version, want, function) = unsafe {
            if v3 {
                let api = crate::fmi3::Fmi3Api::resolve(&library, path, &rel)?;
                (Api::V3(api), c_text((api.get_version)()), "3.0", "fmi3GetVersion")
            } else {
                let api = Fmi2Api::resolve(&library, path, &rel)?;
                (Api::V2(api), c_text((api.get_version)()), "2.0", "fmi2GetVersion")
            }
        };
        if version != want {
            let version = unpack::clip(&version);
            return Err(Error::LoadLibrary {
                fmu: path.to_path_buf(),
                library: rel,
                reason: format!("{function} returns \"{version}\", not \"{want}\""),
            });
        }
        let enumerations = enumerations.unwrap_or_default();
        Ok(Arc::new(Fmu { path: path.to_path_buf(), info, api, enumerations, resource_uri, _library: library, _dir: dir }))
    }

    /// The `.fmu` file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Its variables and units.
    pub fn info(&self) -> &ModelInfo {
        &self.info
    }
    /// The resolved functions.
    pub fn api(&self) -> &Api {
        &self.api
    }
    /// The FMI version of its modelDescription: `"2.0"` or `"3.0"`.
    pub fn fmi_version(&self) -> &'static str {
        match self.api {
            Api::V2(_) => "2.0",
            Api::V3(_) => "3.0",
        }
    }
    /// FMI 3.0: the value references of its Enumeration variables (empty for FMI 2.0).
    pub fn enumerations(&self) -> &[u32] {
        &self.enumerations
    }
    /// `fmuResourceLocation` passed to fmi2Instantiate (`file:///.../resources`), or the
    /// `resourcePath` passed to fmi3InstantiateCoSimulation (`/.../resources/`).
    pub fn resource_uri(&self) -> &str {
        &self.resource_uri
    }
}

/// A shared library that is cut short makes the dynamic loader fault (SIGBUS when it touches
/// the missing pages) instead of failing: before `dlopen`, check that an ELF file parses and
/// that each of its loadable segments lies inside the file. Other formats are left to the
/// loader.
fn check_elf(path: &Path) -> std::result::Result<(), String> {
    use object::{Object, ObjectSegment};
    let data = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
    if !data.starts_with(b"\x7fELF") {
        return Ok(());
    }
    let file = object::File::parse(&*data).map_err(|e| format!("it is not a valid ELF file ({e}); is it truncated?"))?;
    for seg in file.segments() {
        let (offset, size) = seg.file_range();
        if offset.checked_add(size).is_none_or(|end| end > data.len() as u64) {
            return Err(format!(
                "it is truncated: the file has {} bytes but a loadable segment spans bytes {offset}..{}",
                data.len(),
                offset.saturating_add(size)
            ));
        }
    }
    Ok(())
}

/// The model description of an FMU without extracting it or loading its library: for tools
/// that only need its variables (e.g. checking an SSP file's connectors).
pub fn read_model_info(path: &Path) -> Result<ModelInfo> {
    let limits = Limits::from_env().map_err(|reason| Error::Unpack { path: path.to_path_buf(), reason })?;
    let xml = read_model_description(path, &mut open_zip(path)?, &limits)?;
    model_info_of(path, xml).map(|(info, _)| info)
}

fn open_zip(path: &Path) -> Result<zip::ZipArchive<std::io::BufReader<std::fs::File>>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, "open the FMU", e))?;
    zip::ZipArchive::new(std::io::BufReader::new(file)).map_err(|e| Error::BadZip { path: path.to_path_buf(), reason: e.to_string() })
}

/// `modelDescription.xml` straight from the archive (None: absent): a regular file of at
/// most [`Limits::max_xml`] bytes.
fn read_model_description<R: std::io::Read + std::io::Seek>(path: &Path, zip: &mut zip::ZipArchive<R>, limits: &Limits) -> Result<Option<Vec<u8>>> {
    unpack::read_entry(zip, "modelDescription.xml", limits.max_xml, unpack::MAX_XML_ENV)
        .map_err(|reason| Error::ModelDescription { fmu: path.to_path_buf(), reason })
}

/// The modelDescription's bytes (None: absent) as a [`ModelInfo`], FMI 2.0 or 3.0; for FMI
/// 3.0 also the value references of its Enumerations (`Some`, possibly empty).
fn model_info_of(path: &Path, bytes: Option<Vec<u8>>) -> Result<(ModelInfo, Option<Vec<u32>>)> {
    let md_err = |reason: String| Error::ModelDescription { fmu: path.to_path_buf(), reason };
    let xml = match bytes {
        Some(bytes) => String::from_utf8(bytes).map_err(|_| md_err("it is not UTF-8 text".into()))?,
        None => return Err(md_err("the archive has no modelDescription.xml at its root".into())),
    };
    match fmi2_spec::md::fmi_version(&xml) {
        Some(v) if v.trim().starts_with("3.") => {
            let (info, enumerations) = crate::fmi3::md::model_info(&xml).map_err(md_err)?;
            Ok((info, Some(enumerations)))
        }
        Some(v) if !v.trim().starts_with("2.") => {
            let v = unpack::clip(&v);
            Err(md_err(format!("fmiVersion is \"{v}\"; this importer reads FMI 2.0 and FMI 3.0 Co-Simulation FMUs")))
        }
        _ => {
            let md = fmi2_spec::md::parse(&xml).map_err(md_err)?;
            Ok((ModelInfo::from_model_description(&md).map_err(md_err)?, None))
        }
    }
}

/// `file://` URI of an absolute path, percent-encoding what RFC 3986 does not allow raw.
pub fn file_uri(path: &Path) -> String {
    let mut s = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => s.push(b as char),
            _ => s.push_str(&format!("%{b:02X}")),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uri_encodes() {
        assert_eq!(file_uri(Path::new("/tmp/a b/res")), "file:///tmp/a%20b/res");
    }

    #[test]
    fn bad_zip_is_reported() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("broken.fmu");
        std::fs::write(&p, b"this is not a zip archive").unwrap();
        let e = Fmu::open(&p).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::BadZip { .. }), "{msg}");
        assert!(msg.contains("broken.fmu") && msg.contains("not a valid zip archive"), "{msg}");
    }

    fn zip_with(entries: &[(&str, &[u8])]) -> (tempfile::TempDir, PathBuf) {
        use std::io::Write;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.fmu");
        let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
        for (name, bytes) in entries {
            z.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
            z.write_all(bytes).unwrap();
        }
        z.finish().unwrap();
        (dir, p)
    }

    #[test]
    fn missing_model_description_is_reported() {
        let (_d, p) = zip_with(&[("binaries/linux64/x.so", b"")]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains("cannot read its modelDescription.xml") && msg.contains("no modelDescription.xml"), "{msg}");
    }

    #[test]
    fn unreadable_model_description_is_reported() {
        let (_d, p) = zip_with(&[("modelDescription.xml", b"<fmiModelDescription fmiVersion=\"2.0\">")]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains("cannot read its modelDescription.xml"), "{msg}");
    }

    #[test]
    fn an_fmi1_fmu_is_named_as_such() {
        let xml = br#"<?xml version="1.0"?><fmiModelDescription fmiVersion="1.0" modelName="m" guid="{x}"/>"#;
        let (_d, p) = zip_with(&[("modelDescription.xml", xml)]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains("fmiVersion is \"1.0\"; this importer reads FMI 2.0 and FMI 3.0 Co-Simulation FMUs"), "{msg}");
    }

    #[test]
    fn an_fmi3_fmu_without_its_platform_tuple_is_reported() {
        let xml = fmi3_export::md::draft::<fmu_bike::fmu::BikeFmu>();
        let (_d, p) = zip_with(&[("modelDescription.xml", xml.as_bytes()), ("binaries/linux64/fes_bike.so", b"")]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains(&format!("no binary for this platform ({PLATFORM3})")), "{msg}");
        assert!(msg.contains("it has binaries for linux64 only"), "{msg}");
    }

    #[test]
    fn missing_binary_is_reported() {
        let xml = fmi2_export::md::draft_xml::<fmu_bike::fmu::BikeFmu>("bike");
        let (_d, p) = zip_with(&[("modelDescription.xml", xml.as_bytes()), ("binaries/win64/fes_bike.dll", b"")]);
        let e = Fmu::open(&p).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::MissingBinary { .. }), "{msg}");
        assert!(msg.contains("no binary for this platform (linux64)"), "{msg}");
        assert!(msg.contains("binaries/linux64/fes_bike.so") && msg.contains("it has binaries for win64 only"), "{msg}");
    }

    #[test]
    fn only_this_platforms_binaries_are_unpacked() {
        assert!(!other_platform(Path::new(&format!("binaries/{PLATFORM}/m.so"))));
        assert!(other_platform(Path::new("binaries/some-other-platform/m.dll")));
        assert!(other_platform(Path::new("binaries/some-other-platform/sub/dep.dll")));
        assert!(!other_platform(Path::new("binaries/readme.txt")));
        assert!(!other_platform(Path::new("binaries/some-other-platform")));
        assert!(!other_platform(Path::new("resources/binaries/x/y")));
        assert!(!other_platform(Path::new("modelDescription.xml")));
        if let Some(alias) = PLATFORM_ALIAS {
            assert!(!other_platform(Path::new(&format!("binaries/{alias}/m.so"))));
        }
    }

    #[test]
    fn the_platforms_of_an_archive_are_its_library_folders() {
        let names = ["modelDescription.xml", "binaries/win64/m.dll", "binaries/win64/helper.dll", "binaries/aarch64-linux/m.so", "binaries/linux64/", "binaries/linux64/readme.txt", "binaries/x/y/z.so"];
        assert_eq!(platforms_in(names), ["win64", "aarch64-linux"]);
    }

    #[test]
    fn a_library_under_the_fmi3_tuple_of_this_platform_is_found() {
        let Some(alias) = PLATFORM_ALIAS else { return };
        let xml = fmi2_export::md::draft_xml::<fmu_bike::fmu::BikeFmu>("bike");
        let lib = format!("binaries/{alias}/fes_bike.{LIB_SUFFIX}");
        let (_d, p) = zip_with(&[("modelDescription.xml", xml.as_bytes()), (lib.as_str(), b"junk")]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains(&format!("cannot load its shared library `{lib}`")), "{msg}");
    }

    #[test]
    fn unloadable_binary_is_reported() {
        let xml = fmi2_export::md::draft_xml::<fmu_bike::fmu::BikeFmu>("bike");
        let (_d, p) = zip_with(&[("modelDescription.xml", xml.as_bytes()), ("binaries/linux64/fes_bike.so", b"junk")]);
        let msg = Fmu::open(&p).unwrap_err().to_string();
        assert!(msg.contains("cannot load its shared library `binaries/linux64/fes_bike.so`"), "{msg}");
    }
}
