#include "SeisProcess.h"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "TestSupport.h"

namespace seisview::test {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kCannotDropPrivileges = 125;
constexpr int kCannotChangeDirectory = 126;
constexpr int kCannotExec = 127;

void writeAll(int fd, const char* text) {
    std::size_t left = std::strlen(text);
    while (left > 0) {
        const ssize_t n = ::write(fd, text, left);
        if (n <= 0) {
            return;
        }
        text += n;
        left -= static_cast<std::size_t>(n);
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Running the binary

const char* seisExecutable() {
    return SEIS_EXECUTABLE;
}

std::ostream& operator<<(std::ostream& os, const RunResult& r) {
    if (r.timedOut) {
        os << "timed out; ";
    }
    if (r.exited) {
        os << "exit status " << r.status;
    } else {
        os << "killed by signal " << r.signal << " (" << ::strsignal(r.signal) << ")";
    }
    return os << "\n--- stdout ---\n" << r.out << "\n--- stderr ---\n" << r.err << "\n---";
}

Child spawn(const std::vector<std::string>& args, const RunOptions& options) {
    std::vector<std::string> words;
    words.push_back(options.executable);
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& word : words) {
        argv.push_back(word.data());
    }
    argv.push_back(nullptr);
    const std::string directory =
        options.workingDirectory ? options.workingDirectory->string() : std::string();

    Child child;
    int outPipe[2];
    int errPipe[2];
    if (::pipe2(outPipe, O_CLOEXEC) != 0 || ::pipe2(errPipe, O_CLOEXEC) != 0) {
        ADD_FAILURE() << "pipe: " << std::strerror(errno);
        return child;
    }
    const int devNull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t pid = ::fork();
    if (pid < 0) {
        ADD_FAILURE() << "fork: " << std::strerror(errno);
        return child;
    }
    if (pid == 0) {
        // The child: only async-signal-safe calls from here to exec.
        ::dup2(devNull, STDIN_FILENO);
        ::dup2(outPipe[1], STDOUT_FILENO);
        ::dup2(errPipe[1], STDERR_FILENO);
        if (options.group && (::setgroups(0, nullptr) != 0 || ::setgid(*options.group) != 0)) {
            writeAll(STDERR_FILENO, "test child: cannot drop group privileges\n");
            ::_exit(kCannotDropPrivileges);
        }
        if (options.user && ::setuid(*options.user) != 0) {
            writeAll(STDERR_FILENO, "test child: cannot drop user privileges\n");
            ::_exit(kCannotDropPrivileges);
        }
        if (!directory.empty() && ::chdir(directory.c_str()) != 0) {
            writeAll(STDERR_FILENO, "test child: cannot change directory\n");
            ::_exit(kCannotChangeDirectory);
        }
        ::execv(argv[0], argv.data());
        writeAll(STDERR_FILENO, "test child: cannot execute ");
        writeAll(STDERR_FILENO, argv[0]);
        writeAll(STDERR_FILENO, "\n");
        ::_exit(kCannotExec);
    }
    ::close(devNull);
    ::close(outPipe[1]);
    ::close(errPipe[1]);
    child.pid = pid;
    child.out = outPipe[0];
    child.err = errPipe[0];
    return child;
}

RunResult finish(Child& child, std::chrono::seconds timeout) {
    RunResult result;
    if (child.pid < 0) {
        return result;
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    pollfd fds[2] = {{child.out, POLLIN, 0}, {child.err, POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int openPipes = 2;
    while (openPipes > 0) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            result.timedOut = true;
            ::kill(child.pid, SIGKILL);
            break;
        }
        const int ready =
            ::poll(fds, 2, static_cast<int>(std::min<std::int64_t>(left.count(), 1000)));
        if (ready < 0 && errno != EINTR) {
            ADD_FAILURE() << "poll: " << std::strerror(errno);
            ::kill(child.pid, SIGKILL);
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) {
                continue;
            }
            char buffer[65536];
            const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[i]->append(buffer, static_cast<std::size_t>(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[i].fd);
                fds[i].fd = -1;
                --openPipes;
            }
        }
    }
    for (pollfd& fd : fds) {
        if (fd.fd >= 0) {
            ::close(fd.fd);
        }
    }
    int status = 0;
    while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) {
        result.exited = true;
        result.status = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        result.signal = WTERMSIG(status);
    }
    child = Child{};
    return result;
}

RunResult run(const std::vector<std::string>& args, const RunOptions& options) {
    Child child = spawn(args, options);
    return finish(child, options.timeout);
}

bool exitedWith(const RunResult& r, int status) {
    return r.exited && !r.timedOut && r.status == status;
}

// ---------------------------------------------------------------------------------------------
// What it prints

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

bool containsInsensitive(const std::string& text, const std::string& part) {
    return lower(text).find(lower(part)) != std::string::npos;
}

bool parseJson(const std::string& text, json& out) {
    out = json::parse(text, nullptr, /*allow_exceptions=*/false);
    return !out.is_discarded();
}

void expectAxis(const json& axis, std::int64_t first, std::int64_t last, std::int64_t step,
                std::int64_t count) {
    ASSERT_TRUE(axis.is_object()) << axis;
    EXPECT_EQ(axis.at("first"), first) << axis;
    EXPECT_EQ(axis.at("last"), last) << axis;
    EXPECT_EQ(axis.at("step"), step) << axis;
    EXPECT_EQ(axis.at("count"), count) << axis;
}

// ---------------------------------------------------------------------------------------------
// Files

FileState fileState(const fs::path& path) {
    FileState state;
    struct stat info {};
    if (::lstat(path.c_str(), &info) != 0) {
        return state;
    }
    state.exists = true;
    state.regular = S_ISREG(info.st_mode);
    state.directory = S_ISDIR(info.st_mode);
    state.size = static_cast<std::uint64_t>(info.st_size);
    state.mode = info.st_mode;
    state.owner = info.st_uid;
    state.mtimeNs =
        static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    if (state.regular && ::access(path.c_str(), R_OK) == 0) {
        const std::vector<std::uint8_t> bytes = readFile(path);
        state.sha256 = sha256Hex(bytes.data(), bytes.size());
    }
    return state;
}

void expectSameState(const FileState& before, const FileState& after, const fs::path& path) {
    EXPECT_EQ(before.exists, after.exists) << path;
    EXPECT_EQ(before.regular, after.regular) << path;
    EXPECT_EQ(before.directory, after.directory) << path;
    EXPECT_EQ(before.size, after.size) << path;
    EXPECT_EQ(before.mode, after.mode) << path;
    EXPECT_EQ(before.owner, after.owner) << path;
    EXPECT_EQ(before.mtimeNs, after.mtimeNs) << path;
    EXPECT_EQ(before.sha256, after.sha256) << path;
}

void synth(const fs::path& out, const std::vector<std::string>& options) {
    std::vector<std::string> args = {"synth", out.string()};
    args.insert(args.end(), options.begin(), options.end());
    const RunResult r = run(args);
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(fs::is_regular_file(out)) << out;
}

// ---------------------------------------------------------------------------------------------
// The sample formats

void PrintTo(const FormatCase& format, std::ostream* os) {
    *os << format.name;
}

std::string formatCaseName(
    const ::testing::TestParamInfo<std::tuple<FormatCase, std::string>>& param) {
    return std::string(std::get<0>(param.param).name) + "_" + std::get<1>(param.param);
}

}  // namespace seisview::test
