#pragma once
// Whole files written atomically: a reader, a crash, a kill or a full disk leaves either the old
// file or the whole new one, never a part. The one helper for heed's index and result files
// (metrics.json, summary.json, session.json, run.json).

#include <string>
#include <string_view>

namespace heed::io {

/// Writes `content` into a temporary file in the folder of `path` (".NAME.tmp-XXXXXX"), flushes
/// it to the disk, then renames it over `path` (atomic on POSIX file systems). On any failure
/// the temporary is removed, `path` is left as it was, and std::runtime_error names `path` and
/// the reason ("metrics.json: cannot write: No space left on device").
void WriteFileAtomically(const std::string& path, std::string_view content);

}  // namespace heed::io
