//! A ZIP archive of stored (uncompressed) entries: what an FMU is (the FMI standard allows
//! the methods store and deflate). Written by hand in ~80 lines rather than by a crate:
//! the xtask has no dependencies, and a crate would be compiled on every fresh machine
//! for an archive that compression would shrink little (the binary dominates). CRC-32 is
//! the IEEE polynomial, table-free (the archives are megabytes; speed does not matter).

/// The CRC-32 (IEEE 802.3, as ZIP uses it) of `bytes`.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// The archive of `entries` (`(path, contents)`, paths with `/`), stored, with a fixed
/// timestamp (1 January 2000) so the same contents give the same archive.
pub fn archive(entries: &[(&str, &[u8])]) -> Result<Vec<u8>, String> {
    const DOS_TIME: u16 = 0;
    const DOS_DATE: u16 = (20 << 9) | (1 << 5) | 1;
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in entries {
        let size = u32::try_from(data.len()).map_err(|_| format!("{name}: larger than 4 GiB"))?;
        let offset = u32::try_from(out.len()).map_err(|_| "the archive exceeds 4 GiB")?;
        let crc = crc32(data);
        let name_len =
            u16::try_from(name.len()).map_err(|_| format!("{name}: the name is too long"))?;
        let common = |v: &mut Vec<u8>| {
            v.extend(20u16.to_le_bytes()); // version needed: 2.0
            v.extend(0u16.to_le_bytes()); // flags
            v.extend(0u16.to_le_bytes()); // method: stored
            v.extend(DOS_TIME.to_le_bytes());
            v.extend(DOS_DATE.to_le_bytes());
            v.extend(crc.to_le_bytes());
            v.extend(size.to_le_bytes()); // compressed
            v.extend(size.to_le_bytes()); // uncompressed
            v.extend(name_len.to_le_bytes());
            v.extend(0u16.to_le_bytes()); // extra field length
        };
        out.extend(0x0403_4b50u32.to_le_bytes());
        common(&mut out);
        out.extend(name.as_bytes());
        out.extend(*data);
        central.extend(0x0201_4b50u32.to_le_bytes());
        central.extend(20u16.to_le_bytes()); // version made by: 2.0, MS-DOS attributes
        common(&mut central);
        central.extend(0u16.to_le_bytes()); // comment length
        central.extend(0u16.to_le_bytes()); // disk number
        central.extend(0u16.to_le_bytes()); // internal attributes
        central.extend(0u32.to_le_bytes()); // external attributes
        central.extend(offset.to_le_bytes());
        central.extend(name.as_bytes());
    }
    let count = u16::try_from(entries.len()).map_err(|_| "too many entries")?;
    let start = u32::try_from(out.len()).map_err(|_| "the archive exceeds 4 GiB")?;
    let len = u32::try_from(central.len()).map_err(|_| "the directory exceeds 4 GiB")?;
    out.extend(&central);
    out.extend(0x0605_4b50u32.to_le_bytes());
    out.extend(0u16.to_le_bytes()); // this disk
    out.extend(0u16.to_le_bytes()); // disk with the directory
    out.extend(count.to_le_bytes());
    out.extend(count.to_le_bytes());
    out.extend(len.to_le_bytes());
    out.extend(start.to_le_bytes());
    out.extend(0u16.to_le_bytes()); // comment length
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_of_the_check_string() {
        // The standard check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn unzip_reads_it_back() {
        let a = archive(&[("a.txt", b"hello"), ("dir/b.bin", &[0, 1, 2, 255])]).unwrap();
        let dir = std::env::temp_dir().join(format!("xtask-zip-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.zip");
        std::fs::write(&path, &a).unwrap();
        // Python's zipfile is an independent reader.
        let ok = std::process::Command::new("python3")
            .args([
                "-c",
                "import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); assert z.testzip() is None; \
                 assert z.read('a.txt') == b'hello'; assert z.read('dir/b.bin') == bytes([0, 1, 2, 255])",
            ])
            .arg(&path)
            .status();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(
            ok.expect("python3 runs (every machine of the project has it)")
                .success(),
            "zipfile rejected the archive"
        );
    }
}
