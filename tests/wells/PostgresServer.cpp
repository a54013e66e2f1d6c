#include "PostgresServer.h"

#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "Connection.h"

namespace seisview::test {

namespace {

namespace fs = std::filesystem;

// Under /tmp rather than $TMPDIR: a socket path must fit in 107 bytes, and when we run as root
// the unprivileged server must be able to reach its folder.
constexpr const char* kTmp = "/tmp";
constexpr const char* kPrefix = "seisview-pg-";
constexpr int kPort = 5432;  // the socket is in our own folder, so the port is never taken

struct Binaries {
    fs::path initdb;
    fs::path pgCtl;
};

bool executable(const fs::path& p) {
    return ::access(p.c_str(), X_OK) == 0;
}

/// initdb and pg_ctl of the highest version under /usr/lib/postgresql (Debian keeps them off
/// PATH), else on PATH.
std::optional<Binaries> findBinaries() {
    std::error_code ec;
    std::optional<Binaries> best;
    int bestVersion = -1;
    for (const auto& entry : fs::directory_iterator("/usr/lib/postgresql", ec)) {
        const std::string name = entry.path().filename().string();
        char* end = nullptr;
        const long version = std::strtol(name.c_str(), &end, 10);
        const fs::path bin = entry.path() / "bin";
        if (end != name.c_str() && version > bestVersion && executable(bin / "initdb") &&
            executable(bin / "pg_ctl")) {
            best = Binaries{bin / "initdb", bin / "pg_ctl"};
            bestVersion = static_cast<int>(version);
        }
    }
    if (best) {
        return best;
    }
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path != nullptr ? path : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        if (!dir.empty() && executable(fs::path(dir) / "initdb") &&
            executable(fs::path(dir) / "pg_ctl")) {
            return Binaries{fs::path(dir) / "initdb", fs::path(dir) / "pg_ctl"};
        }
    }
    return std::nullopt;
}

/// Who runs the server: initdb and postgres refuse root, so as root we hand them to nobody.
struct User {
    uid_t uid;
    gid_t gid;
};

std::optional<User> serverUser() {
    if (::geteuid() != 0) {
        return std::nullopt;
    }
    const passwd* nobody = ::getpwnam("nobody");
    if (nobody == nullptr) {
        throw std::runtime_error(
            "running as root, and there is no user 'nobody' to run PostgreSQL as");
    }
    return User{nobody->pw_uid, nobody->pw_gid};
}

/// Becomes `user` in a child just forked; only async-signal-safe calls.
bool becomeUser(const std::optional<User>& user) {
    return !user ||
           (::setgroups(0, nullptr) == 0 && ::setgid(user->gid) == 0 && ::setuid(user->uid) == 0);
}

std::vector<char*> argvOf(std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (auto& a : args) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    return argv;
}

/// Runs a program to its end as `user` in `dir`, its output appended to `log`; its exit status.
int run(std::vector<std::string> args, const std::optional<User>& user, const fs::path& dir,
        const fs::path& log) {
    std::vector<char*> argv = argvOf(args);
    const pid_t pid = ::fork();
    if (pid < 0) {
        throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
        const int in = ::open("/dev/null", O_RDONLY);
        if (!becomeUser(user) || ::chdir(dir.c_str()) != 0 || in < 0) {
            ::_exit(126);
        }
        const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
        if (out < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0) {
            ::_exit(126);
        }
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
        }
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string tail(const fs::path& file) {
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    constexpr std::size_t kTail = 2000;
    return text.size() > kTail ? text.substr(text.size() - kTail) : text;
}

std::string percentEncoded(const std::string& s) {
    static const char* hex = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || std::strchr("-._~/", c) != nullptr) {
            out += static_cast<char>(c);
        } else {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return out;
}

/// Removes the folders of earlier runs whose process is gone (their watchdog was killed too),
/// stopping a server still running in one.
void removeLeftovers(const Binaries& bin, const std::optional<User>& user) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(kTmp, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(kPrefix, 0) != 0) {
            continue;
        }
        const long pid = std::strtol(name.c_str() + std::strlen(kPrefix), nullptr, 10);
        if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) {
            continue;  // still running (or not ours to judge)
        }
        const fs::path data = entry.path() / "data";
        if (fs::exists(data / "postmaster.pid", ec)) {
            run({bin.pgCtl.string(), "-D", data.string(), "-m", "immediate", "-s", "stop"}, user,
                entry.path(), "/dev/null");
        }
        fs::remove_all(entry.path(), ec);
    }
}

class Server {
  public:
    explicit Server(const Binaries& bin) : bin_(bin), user_(serverUser()) {
        removeLeftovers(bin_, user_);
        std::string pattern =
            std::string(kTmp) + "/" + kPrefix + std::to_string(::getpid()) + "-XXXXXX";
        if (::mkdtemp(pattern.data()) == nullptr) {
            throw std::runtime_error("cannot create a folder under /tmp for PostgreSQL: " +
                                     std::string(std::strerror(errno)));
        }
        root_ = pattern;
        data_ = root_ / "data";
        socket_ = root_ / "socket";
        log_ = root_ / "setup.log";
        try {
            fs::create_directory(socket_);
            ::chmod(socket_.c_str(), 0700);
            if (user_ && (::chown(root_.c_str(), user_->uid, user_->gid) != 0 ||
                          ::chown(socket_.c_str(), user_->uid, user_->gid) != 0)) {
                throw std::runtime_error("cannot hand " + root_.string() +
                                         " to the user 'nobody': " + std::strerror(errno));
            }
            startWatchdog();
            start();
        } catch (...) {
            stop();
            throw;
        }
    }

    ~Server() { stop(); }
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    std::string uri(const std::string& database) const {
        return "postgresql://seisview@/" + database + "?host=" + percentEncoded(socket_.string()) +
               "&port=" + std::to_string(kPort);
    }

    std::string freshDatabase() {
        const std::string name = "test_" + std::to_string(++databases_);
        if (!admin_) {
            admin_ = wells::detail::openPostgres(uri("postgres"));
        }
        admin_->execute("CREATE DATABASE " + name);
        return uri(name);
    }

  private:
    void start() {
        // initdb takes most of the start (1.5 s or more): a pristine cluster is kept in /tmp for
        // the next test process (ctest runs each test in its own), and a copy takes 0.2 s.
        const bool copied = copyTemplate();
        if (!copied) {
            initdb();
        }
        std::string failure = configureAndStart();
        if (!failure.empty() && copied) {
            // A damaged template must not break the tests: drop it and start afresh.
            std::error_code ec;
            fs::remove_all(templatePath(), ec);
            fs::remove_all(data_, ec);
            initdb();
            failure = configureAndStart();
        }
        if (!failure.empty()) {
            throw std::runtime_error(failure);
        }
        running_ = true;
    }

    /// The cached cluster of this PostgreSQL build and server user.
    fs::path templatePath() const {
        struct stat st {};
        ::stat(bin_.initdb.c_str(), &st);
        const std::string key = bin_.initdb.string() + ":" + std::to_string(st.st_size) + ":" +
                                std::to_string(st.st_mtime) + ":" +
                                std::to_string(user_ ? user_->uid : ::geteuid());
        std::ostringstream name;
        name << kTmp << "/seisview-pgtemplate-" << std::hex << std::hash<std::string>()(key);
        return name.str();
    }

    bool copyTemplate() {
        const fs::path from = templatePath();
        struct stat st {};
        const uid_t owner = user_ ? user_->uid : ::geteuid();
        if (::stat(from.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != owner) {
            return false;
        }
        if (run({"/bin/cp", "-a", from.string(), data_.string()}, user_, root_, log_) == 0) {
            return true;
        }
        std::error_code ec;
        fs::remove_all(data_, ec);
        return false;
    }

    void initdb() {
        const int status = run({bin_.initdb.string(), "-D", data_.string(), "-A", "trust", "-U",
                                "seisview", "--no-sync", "-E", "UTF8", "--locale=C"},
                               user_, root_, log_);
        if (status != 0) {
            throw std::runtime_error("initdb failed (" + std::to_string(status) +
                                     "): " + tail(log_));
        }
        // Kept for the next process when it can be: copied inside our folder, then renamed into
        // place whole (a rename fails when another process got there first).
        const fs::path copy = root_ / "template";
        std::error_code ec;
        if (run({"/bin/cp", "-a", data_.string(), copy.string()}, user_, root_, log_) == 0) {
            fs::rename(copy, templatePath(), ec);
        }
        fs::remove_all(copy, ec);
    }

    /// Empty, or why the server did not start.
    std::string configureAndStart() {
        // Nothing durable and nothing on the network: a test server lives for one process.
        std::ofstream conf(data_ / "postgresql.conf", std::ios::app);
        conf << "\n# seisview tests\n"
             << "listen_addresses = ''\n"
             << "unix_socket_directories = '" << socket_.string() << "'\n"
             << "port = " << kPort << "\n"
             << "fsync = off\nsynchronous_commit = off\nfull_page_writes = off\n"
             << "shared_buffers = 16MB\nmax_connections = 40\n"
             << "wal_level = minimal\nmax_wal_senders = 0\nautovacuum = off\n";
        conf.close();
        if (!conf) {
            return "cannot write " + (data_ / "postgresql.conf").string();
        }
        const fs::path serverLog = root_ / "server.log";
        const int started = run({bin_.pgCtl.string(), "-D", data_.string(), "-l",
                                 serverLog.string(), "-w", "-t", "30", "-s", "start"},
                                user_, root_, log_);
        if (started != 0) {
            return "pg_ctl start failed (" + std::to_string(started) + "): " + tail(log_) +
                   tail(serverLog);
        }
        return "";
    }

    // A child in its own session that waits for the end of a pipe only we hold: when this process
    // goes, however it goes, the pipe ends and the child stops the server and removes the folder.
    void startWatchdog() {
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC) != 0) {
            throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
        }
        std::vector<std::string> args = {
            "/bin/sh",
            "-c",
            "read ignored; if [ -f \"$2/postmaster.pid\" ]; then \"$1\" -D \"$2\" -m immediate "
            "-s stop; fi; rm -rf \"$3\"",
            "seisview-pg-watchdog",
            bin_.pgCtl.string(),
            data_.string(),
            root_.string()};
        std::vector<char*> argv = argvOf(args);
        const pid_t pid = ::fork();
        if (pid < 0) {
            ::close(fds[0]);
            ::close(fds[1]);
            throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
        }
        if (pid == 0) {
            // Its own session: a Ctrl-C to the tests must not take the watchdog with them.
            const int null = ::open("/dev/null", O_WRONLY);
            if (::setsid() < 0 || !becomeUser(user_) || ::chdir("/") != 0 || null < 0 ||
                ::dup2(fds[0], 0) < 0 || ::dup2(null, 1) < 0 || ::dup2(null, 2) < 0) {
                ::_exit(126);
            }
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
        ::close(fds[0]);
        watchdogPipe_ = fds[1];
        watchdog_ = pid;
    }

    void stop() {
        admin_.reset();
        if (running_) {
            run({bin_.pgCtl.string(), "-D", data_.string(), "-m", "immediate", "-s", "stop"}, user_,
                root_, log_);
            running_ = false;
        }
        std::error_code ec;
        fs::remove_all(root_, ec);
        if (watchdogPipe_ >= 0) {
            ::close(watchdogPipe_);  // the watchdog finds nothing left and ends
            watchdogPipe_ = -1;
            int status = 0;
            ::waitpid(watchdog_, &status, 0);
        }
    }

    Binaries bin_;
    std::optional<User> user_;
    fs::path root_;
    fs::path data_;
    fs::path socket_;
    fs::path log_;
    bool running_ = false;
    int watchdogPipe_ = -1;
    pid_t watchdog_ = -1;
    int databases_ = 0;
    std::unique_ptr<wells::detail::Connection> admin_;
};

/// The one server of this process, started on first use and stopped by the destructor of this
/// function-local static at exit (whether the tests passed or not).
struct State {
    std::mutex mutex;
    bool tried = false;
    std::string error;
    std::unique_ptr<Server> server;
};

State& state() {
    static State s;
    return s;
}

Server* server(std::string* why) {
    State& s = state();
    if (!s.tried) {
        s.tried = true;
        if (const auto bin = findBinaries()) {
            try {
                s.server = std::make_unique<Server>(*bin);
            } catch (const std::exception& e) {
                s.error =
                    std::string("cannot start a PostgreSQL server for the tests: ") + e.what();
            }
        } else {
            s.error =
                "PostgreSQL is not installed (no initdb and pg_ctl under /usr/lib/postgresql/*/bin "
                "or on PATH): install the Debian package postgresql (scripts/setup.sh)";
        }
    }
    if (why != nullptr) {
        *why = s.error;
    }
    return s.server.get();
}

}  // namespace

bool postgresAvailable(std::string* why) {
    std::lock_guard<std::mutex> lock(state().mutex);
    return server(why) != nullptr;
}

std::string freshDatabaseUri() {
    std::lock_guard<std::mutex> lock(state().mutex);
    std::string why;
    Server* s = server(&why);
    if (s == nullptr) {
        throw std::runtime_error(why);
    }
    return s->freshDatabase();
}

}  // namespace seisview::test
