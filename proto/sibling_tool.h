// The executables that ship beside dynamics_client (git-style: `dynamics_client dataset`
// runs dynamics_client-dataset, `dynamics_client import` runs dynamics_client-import),
// so that the thin client links none of what they need (CGAL, Embree, OpenCV, Coin,
// Assimp). A tool is looked for, in order: next to the running executable, in the build
// tree's dynamics_client/ folder (tests run from the build), then on PATH.
//
// Thread safety: FindSiblingTool and RunToolCapture may be called from any thread;
// ExecSiblingTool replaces the process.
#pragma once

#include <string>
#include <vector>

namespace bathyray {

// The folder of the running executable (/proc/self/exe), or "" when unknown.
std::string ExecutableDir();

// The places tried for `name`, in order (PATH last, as "PATH").
std::vector<std::string> SiblingToolCandidates(const std::string& name);

// The tool's path, or "" when none of the candidates is an executable file.
std::string FindSiblingTool(const std::string& name);

// Throws std::runtime_error naming the tool, where it was looked for and what needs it
// (`purpose`, e.g. "dynamics_client import") when it is not found.
std::string RequireSiblingTool(const std::string& name, const std::string& purpose);

// Runs `path` with argv (argv[0] included), its standard error shared with this
// process, its standard output collected into *out. Returns the exit code (128 + signal
// when it was killed). Throws std::runtime_error when it cannot be started.
int RunToolCapture(const std::string& path, const std::vector<std::string>& argv, std::string* out);

// Runs `path` with argv (argv[0] included) sharing this process's standard streams and
// waits for it; returns its exit code (128 + signal when killed). While it runs this
// process ignores SIGINT and SIGTERM (the tool gets them with the default action, or
// its own handlers), so Ctrl-C reaches the tool alone. Throws std::runtime_error when
// it cannot be started.
int RunTool(const std::string& path, const std::vector<std::string>& argv);

// Replaces this process by `path` with argv (argv[0] included); returns only on failure,
// throwing std::runtime_error with the system's reason.
[[noreturn]] void ExecSiblingTool(const std::string& path, const std::vector<std::string>& argv);

}  // namespace bathyray
