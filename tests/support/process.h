// tests/support/process.h: what the tests that run the built apps as processes share: reading files, running
// a shell line with its output captured, starting a process in the background, and comparing run folders
// without their wall-clock column.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace testing_support {

struct ProcessResult {
    int status = -1;  // exit status; -1 if the process did not exit normally (a signal)
    std::string out;
    std::string err;
    double seconds = 0.0;
};

inline std::string slurp(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

inline void spit(const std::filesystem::path& path, const std::string& text)
{
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// An empty folder `root/name`, made afresh.
inline std::filesystem::path freshFolder(const std::filesystem::path& root, const std::string& name)
{
    const std::filesystem::path dir = root / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Runs the shell line `command` in `cwd`, capturing stdout and stderr through files in `cwd` (removed after).
inline ProcessResult runShell(const std::filesystem::path& cwd, const std::string& command)
{
    const std::filesystem::path out = cwd / ".stdout", err = cwd / ".stderr";
    const std::string line =
        "cd '" + cwd.string() + "' && " + command + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const auto start = std::chrono::steady_clock::now();
    const int raw = std::system(line.c_str());
    ProcessResult result;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    result.out = slurp(out);
    result.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return result;
}

// Starts `program args...` in `cwd` without waiting: stdout to /dev/null, stderr to `errPath`. `inChild` runs in
// the child just before the exec (e.g. setrlimit; it may _exit). Returns the pid, for waitpid.
inline pid_t startProcess(const std::filesystem::path& cwd, const std::string& program,
                          const std::vector<std::string>& args, const std::filesystem::path& errPath,
                          const std::function<void()>& inChild = {})
{
    const pid_t pid = fork();
    if (pid != 0) return pid;
    if (chdir(cwd.c_str()) != 0) _exit(120);
    const int err = open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_WRONLY);
    if (err < 0 || null < 0) _exit(121);
    dup2(null, 1);
    dup2(err, 2);
    if (inChild) inChild();
    std::vector<std::string> copies{program};
    copies.insert(copies.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(123);
}

inline std::vector<std::string> lines(const std::string& text)
{
    std::vector<std::string> result;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) result.push_back(line);
    return result;
}

// A generations.csv without its last column (seconds, the only one that depends on the machine's speed).
inline std::string withoutSeconds(const std::filesystem::path& csv)
{
    std::string result;
    for (const std::string& line : lines(slurp(csv))) result += line.substr(0, line.rfind(',')) + "\n";
    return result;
}

// Field 5 of /proc/PID/stat: the process group.
inline pid_t processGroup(pid_t pid)
{
    const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
    std::istringstream in(stat.substr(stat.rfind(')') + 2));
    std::string state;
    pid_t parent = 0, group = 0;
    in >> state >> parent >> group;
    return group;
}

// Whether process `pid` is gone (or a zombie nobody has reaped yet), waiting up to `seconds` for it.
inline bool gone(pid_t pid, double seconds)
{
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    do {
        const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
        const std::size_t close = stat.rfind(')');
        if (stat.empty() || (close != std::string::npos && stat.compare(close + 2, 1, "Z") == 0)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (std::chrono::steady_clock::now() < until);
    return false;
}

// The names in `folder` of the temporaries a writer leaves (`<file>.tmp.<pid>`).
inline std::vector<std::string> temporariesIn(const std::filesystem::path& folder)
{
    std::vector<std::string> found;
    for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(folder))
        if (e.path().filename().string().find(".tmp") != std::string::npos)
            found.push_back(e.path().filename().string());
    return found;
}

}  // namespace testing_support
