// study/src/child_process.cpp: fork/exec of a helper program with its own process group and parent-death signal.
#include "study/child_process.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace study {

namespace {

constexpr int kPollMilliseconds = 20;          // how often a stop request and the child's end are looked at
constexpr std::size_t kMaxOutput = 64 * 1024;  // of the child's output kept

// What the child reports through its close-on-exec pipe when its set-up or exec fails: the step and errno.
struct SetupFailure {
    int step;
    int error;
};

constexpr const char* kSteps[] = {"cannot start", "cannot open /dev/null for", "cannot enter the folder for",
                                  "cannot run"};

// In the child, between fork and exec: only async-signal-safe calls (the parent may have other threads).
[[noreturn]] void childSetup(pid_t parent, const char* executable, char* const* argv, const char* cwd, int report,
                             int output)
{
    const auto failed = [report](int step) {
        const SetupFailure failure{step, errno};
        [[maybe_unused]] const ssize_t written = ::write(report, &failure, sizeof failure);
        ::_exit(127);
    };
    ::setpgid(0, 0);
    // SIGKILL once the forking thread ends; if the parent died before this line, no signal will come: leave.
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) failed(0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null < 0) failed(1);
    if (::dup2(null, STDIN_FILENO) < 0 || ::dup2(output, STDOUT_FILENO) < 0 || ::dup2(output, STDERR_FILENO) < 0)
        failed(0);
    if (::chdir(cwd) != 0) failed(2);
    // Nothing else of the parent's (an MPI socket, a file a library left open) reaches the program; where the
    // kernel lacks close_range, only the close-on-exec ones (the folder lock among them) are closed.
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    ::execv(executable, argv);
    failed(3);
    ::_exit(127);  // failed() does not return
}

// Kills and reaps the child's group unless the child has been reaped already (an exception on the way).
class ChildGuard {
public:
    explicit ChildGuard(pid_t pid) : m_pid(pid) {}
    ChildGuard(const ChildGuard&) = delete;
    ChildGuard& operator=(const ChildGuard&) = delete;
    ~ChildGuard()
    {
        if (m_pid > 0) kill();
    }
    // SIGKILL to the whole group (a helper's own children too), then reaps the child. Returns its wait status.
    int kill()
    {
        ::kill(-m_pid, SIGKILL);
        ::kill(m_pid, SIGKILL);  // in case it had not made its group yet
        return reap();
    }
    int reap()
    {
        int status = 0;
        while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {}
        m_pid = -1;
        return status;
    }
    // Whether the child has ended (and then its status, reaped).
    bool ended(int& status)
    {
        const pid_t done = ::waitpid(m_pid, &status, WNOHANG);
        if (done != m_pid) return false;
        m_pid = -1;
        return true;
    }

private:
    pid_t m_pid;
};

class Fd {
public:
    explicit Fd(int fd = -1) : m_fd(fd) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() { close(); }
    void close()
    {
        if (m_fd >= 0) ::close(m_fd);
        m_fd = -1;
    }
    int get() const { return m_fd; }

private:
    int m_fd;
};

bool stopRequested(const std::atomic<int>* stopRequest) { return stopRequest != nullptr && stopRequest->load() != 0; }

ChildResult ended(int status, std::string output)
{
    ChildResult result;
    result.output = std::move(output);
    if (WIFEXITED(status)) {
        result.end = ChildResult::End::Exited;
        result.code = WEXITSTATUS(status);
    } else {
        result.end = ChildResult::End::Signalled;
        result.code = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    }
    return result;
}

}  // namespace

std::optional<std::string> findOnPath(const std::string& program)
{
    if (program.empty()) return std::nullopt;
    if (program.find('/') != std::string::npos)
        return ::access(program.c_str(), X_OK) == 0 ? std::optional<std::string>(program) : std::nullopt;
    const char* path = std::getenv("PATH");
    const std::string folders = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
    for (std::size_t begin = 0; begin <= folders.size();) {
        std::size_t end = folders.find(':', begin);
        if (end == std::string::npos) end = folders.size();
        const std::string folder = end == begin ? "." : folders.substr(begin, end - begin);  // an empty entry: "."
        const std::string candidate = folder + "/" + program;
        struct stat info {};
        if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        begin = end + 1;
    }
    return std::nullopt;
}

ChildResult runChild(const std::string& executable, const std::vector<std::string>& args, const std::string& cwd,
                     const std::atomic<int>* stopRequest)
{
    ChildResult result;
    // Everything the child needs is made before fork: after it, the child may only make async-signal-safe calls.
    std::vector<std::string> copies{executable};
    copies.insert(copies.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : copies) argv.push_back(arg.data());
    argv.push_back(nullptr);

    int reportPipe[2], outputPipe[2];
    if (::pipe2(reportPipe, O_CLOEXEC) != 0) {
        result.error = std::string("cannot start ") + executable + ": " + std::strerror(errno);
        return result;
    }
    Fd reportRead(reportPipe[0]), reportWrite(reportPipe[1]);
    if (::pipe2(outputPipe, O_CLOEXEC) != 0) {
        result.error = std::string("cannot start ") + executable + ": " + std::strerror(errno);
        return result;
    }
    Fd outputRead(outputPipe[0]), outputWrite(outputPipe[1]);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        result.error = std::string("cannot start ") + executable + ": " + std::strerror(errno);
        return result;
    }
    if (pid == 0)
        childSetup(parent, executable.c_str(), argv.data(), cwd.c_str(), reportWrite.get(), outputWrite.get());
    ChildGuard child(pid);
    ::setpgid(pid, pid);  // also here, so the group exists before any kill below (one of the two calls wins)
    reportWrite.close();
    outputWrite.close();

    SetupFailure failure{};
    ssize_t got;
    while ((got = ::read(reportRead.get(), &failure, sizeof failure)) < 0 && errno == EINTR) {}
    if (got == static_cast<ssize_t>(sizeof failure)) {
        child.reap();
        result.error = std::string(kSteps[failure.step]) + " " + executable + ": " + std::strerror(failure.error);
        return result;
    }

    // The output is read while the child runs (a full pipe would stall it) and kept up to a bound (only its
    // first line is shown); a stop request is seen within one poll period.
    std::string output;
    const auto keep = [&output](const char* bytes, ssize_t n) {
        if (n > 0 && output.size() < kMaxOutput)
            output.append(bytes, std::min(static_cast<std::size_t>(n), kMaxOutput - output.size()));
    };
    char buffer[4096];
    bool open = true;
    int status = 0;
    for (;;) {
        if (stopRequested(stopRequest)) {
            child.kill();
            result.end = ChildResult::End::Interrupted;
            result.code = stopRequest->load();
            result.output = std::move(output);
            return result;
        }
        if (open) {
            pollfd readable{outputRead.get(), POLLIN, 0};
            if (::poll(&readable, 1, kPollMilliseconds) > 0) {
                const ssize_t n = ::read(outputRead.get(), buffer, sizeof buffer);
                keep(buffer, n);
                if (n == 0 || (n < 0 && errno != EINTR)) open = false;
            }
        } else {
            ::usleep(kPollMilliseconds * 1000);
        }
        if (child.ended(status)) {
            // What it wrote before it ended is in the pipe; a grandchild holding the pipe open is not waited for.
            pollfd readable{outputRead.get(), POLLIN, 0};
            for (int i = 0; open && i < 1024 && ::poll(&readable, 1, 0) > 0; ++i) {
                const ssize_t n = ::read(outputRead.get(), buffer, sizeof buffer);
                keep(buffer, n);
                if (n <= 0) open = false;
            }
            break;
        }
    }
    return ended(status, std::move(output));
}

std::string shellWord(const std::string& word)
{
    static constexpr const char* kPlain = "_-./+,:=%@";
    bool plain = !word.empty();
    for (char c : word) {
        const bool alphanumeric = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
        if (!alphanumeric && std::strchr(kPlain, c) == nullptr) plain = false;
    }
    if (plain) return word;
    std::string quoted = "'";
    for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

std::string describeEnd(const ChildResult& result)
{
    switch (result.end) {
    case ChildResult::End::NotStarted: return "could not be started: " + result.error;
    case ChildResult::End::Exited: return "exited with status " + std::to_string(result.code);
    case ChildResult::End::Signalled: {
        const char* name = ::strsignal(result.code);
        return "was killed by signal " + std::to_string(result.code) +
            (name != nullptr ? std::string(" (") + name + ")" : "");
    }
    case ChildResult::End::Interrupted:
        return "was stopped by signal " + std::to_string(result.code) + " (the stop request)";
    }
    return "ended";
}

}  // namespace study
