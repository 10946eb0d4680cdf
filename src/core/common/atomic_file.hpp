#pragma once
// Replacing a file so that a reader, or a crash, never sees half of it: the text is written to
// a temporary beside the file (<path>.tmp, in the same folder so that the rename cannot cross
// file systems), which then replaces the file by one rename (atomic on POSIX file systems). For
// the JSON files forearm rewrites while others may read them: calibration files, TAC summaries.

#include <stdexcept>
#include <string>

namespace forearm {

class AtomicFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `text` to `path` as above. On failure throws AtomicFileError, one line naming the path
// and the reason ("cannot write 'out/c.json': cannot create its temporary 'out/c.json.tmp': No
// such file or directory"); the temporary is then removed and a file already at `path` is left
// as it was.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace forearm
