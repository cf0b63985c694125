#pragma once
// What checkMesh's log says of a mesh. checkMesh exits 0 even when a check
// fails; its summary line ("Mesh OK." or "Failed N mesh checks.") decides, and
// the lines it marks with "***" say which checks failed and by how much.

#include <string>
#include <vector>

namespace diefill::cfd {

// Whether the log ends its checks with "Mesh OK.".
bool mesh_ok(const std::string& check_mesh_log);

// The log's lines that report a failed check ("***..."), then its summary
// line ("Failed N mesh checks."), each without leading blanks; empty when none.
std::vector<std::string> failed_mesh_checks(const std::string& check_mesh_log);

}  // namespace diefill::cfd
