#pragma once
/// Who may do what, in the server's three modes (ApiOptions):
///   open      no token: everyone may create, command, cancel and delete every run;
///   token     --token: only the token's holder (the teacher) writes; everyone watches;
///   students  --students --token: a lab class. A student gets a signed identity (POST
///             /api/session: the octosim_student cookie, identity/student_cookie.hpp) and
///             creates runs and sweeps that are theirs: only they or the teacher may command,
///             cancel or delete them. Everyone still watches, lists, replays and downloads.
/// The same rules hold on every way in (REST, the run's WebSocket, Foxglove's /commands): the
/// sessions ask Access as the routes do. Nothing here blocks; the owner of a run comes from
/// the service.

#include <optional>
#include <string>
#include <string_view>

#include "http/http_types.hpp"
#include "identity/student_cookie.hpp"
#include "service/owner.hpp"

namespace octosim::http {

struct ApiOptions;

enum class AccessMode { open, token, students };
const char* to_string(AccessMode mode);

inline constexpr std::string_view kStudentCookie = "octosim_student";

/// Who sends a request.
struct Caller {
  enum class Kind { anonymous, student, teacher };
  Kind kind = Kind::anonymous;
  std::string id, name;  // a student's
  bool teacher() const { return kind == Kind::teacher; }
  bool student() const { return kind == Kind::student; }
  /// The owner a run or sweep this caller creates is recorded with (none but for a student).
  service::Owner as_owner() const { return student() ? service::Owner{id, name} : service::Owner{}; }
};

/// A refusal: 401 (no identity, or no token) or 403 (not the owner), as a problem or a stream
/// error's detail.
struct Refused {
  int status = 403;
  std::string slug;  // urn:octosim:problem:<slug>
  std::string detail;
};
Response to_problem(const Refused& r);

class Access {
 public:
  /// `options` must outlive this.
  explicit Access(const ApiOptions& options);

  AccessMode mode() const { return mode_; }
  bool students() const { return mode_ == AccessMode::students; }

  /// The teacher: "Authorization: Bearer <token>" or, for a WebSocket, `query_token` (its
  /// ?token=). A student (students mode only): a valid octosim_student cookie on a request
  /// with no Origin or an allowed one (a cookie rides along on requests other sites cause;
  /// their Origin gives them away). Else nobody.
  Caller caller(const Request& req, std::string_view query_token = {}) const;

  /// Whether a browser Origin may open a WebSocket or use a cookie: none (not a browser), the
  /// server's own (http(s)://<Host>), or one of allow_origins.
  bool origin_allowed(const Request& req) const;
  /// The Origin to echo in Access-Control-Allow-Origin, when it is in allow_origins.
  std::optional<std::string> cors_origin(const Request& req) const;

  /// Whether the decision on changing something needs its owner (a student in students mode).
  bool needs_owner(const Caller& caller) const { return students() && caller.student(); }
  /// Why `caller` may not `action` ("command", "cancel", "delete") the `thing` ("run",
  /// "sweep") owned by `owner` (nullptr: not looked up, when !needs_owner(caller)); nullopt
  /// when they may.
  std::optional<Refused> may_change(const Caller& caller, const service::Owner* owner, std::string_view thing,
                                    std::string_view action) const;
  /// Why `caller` may not create a run or a sweep; nullopt when they may.
  std::optional<Refused> may_create(const Caller& caller) const;

  /// The Set-Cookie value that gives a browser `who`'s identity, and the one that takes it away.
  std::string set_cookie(const identity::StudentIdentity& who) const;
  std::string clear_cookie() const;

 private:
  bool is_teacher(const Request& req, std::string_view query_token) const;
  const ApiOptions& options_;
  AccessMode mode_;
};

}  // namespace octosim::http
