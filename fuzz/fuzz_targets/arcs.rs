//! Fuzzes the CLI's loader of arcs files: any bytes are loaded or rejected with
//! exit status 2 or 1 and a message, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use microkin_app::inputs::Loader;

fuzz_target!(|data: &[u8]| {
    if let Err(rejection) = Loader::Arcs.load(data) {
        assert!(matches!(rejection.status, 1 | 2), "{rejection:?}");
        assert!(!rejection.message.is_empty());
    }
});
