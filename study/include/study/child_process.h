// study/child_process.h: running a helper program (gnuplot) without a shell, tied to the process that started it.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace study {

/// How a child process ended.
struct ChildResult {
    enum class End {
        NotStarted,   ///< fork, exec or the child's set-up failed; `error` says why
        Exited,       ///< exited by itself; `code` is its exit status
        Signalled,    ///< killed by a signal it did not ask for; `code` is the signal
        Interrupted,  ///< the caller's stop request came first: the child's group was killed; `code` is the request
    };
    End end = End::NotStarted;
    int code = 0;
    std::string output;  ///< what it wrote to stdout and stderr (interleaved)
    std::string error;   ///< NotStarted: the reason, e.g. "cannot run /usr/bin/gnuplot: Permission denied"
};

/// The first executable `program` in the folders of $PATH (as execvp would pick it), or none.
std::optional<std::string> findOnPath(const std::string& program);

/// Runs `executable` (a path) with `args` in the folder `cwd` and waits for it. No shell is involved: every
/// argument reaches the program as it is. The child gets stdin from /dev/null, stdout and stderr captured
/// (`output`), its own process group (a Ctrl-C to the caller's group reaches the caller only, which decides),
/// and SIGKILL as its parent-death signal: if the calling thread dies (kill -9 of evolve) the child dies with
/// it, so no orphan keeps writing into a folder the next job holds. Call it from a thread that lives as long
/// as the child should (the main thread): the parent-death signal follows the thread that forked.
/// If `stopRequest` is given, it is polled (every 20 ms) while the child runs; once non-zero the child's whole
/// group is killed (SIGKILL) and reaped, and the result is Interrupted with `code` the request's value. An
/// exception (out of memory while reading the output) also kills and reaps the child before it leaves.
ChildResult runChild(const std::string& executable, const std::vector<std::string>& args, const std::string& cwd,
                     const std::atomic<int>* stopRequest = nullptr);

/// `word` as a person may paste it into a POSIX shell in a command the tools suggest ("continue with `evolve
/// --resume DIR`"): as it is if every character is a letter, digit or one of `_-./+,:=%@`, else single-quoted
/// with each `'` written `'\''`. A folder named `$(...)` is then shown as data, not run when pasted.
std::string shellWord(const std::string& word);

/// One line for a child that did not exit 0: "exited with status N", "was killed by signal N (Killed)",
/// "could not be started: <why>", "was stopped by signal N (the stop request)".
std::string describeEnd(const ChildResult& result);

}  // namespace study
