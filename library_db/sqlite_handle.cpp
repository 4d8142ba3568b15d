#include "sqlite_handle.hpp"

namespace soilunit::library {

Connection::Connection(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw LibraryError(path + ": cannot open the library database: " + msg);
  }
  // Another process (a second campaign, a query) may hold the write lock for
  // the length of one transaction: wait for it rather than fail.
  sqlite3_busy_timeout(db_, 10000);
}

Connection::~Connection() { sqlite3_close(db_); }

void Connection::fail(const std::string& what) const {
  throw LibraryError(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void Connection::execute(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string msg = error ? error : "unknown error";
    sqlite3_free(error);
    throw LibraryError(path_ + ": " + msg + " (in: " + sql.substr(0, 80) + ")");
  }
}

Statement Connection::prepare(const std::string& sql) { return Statement(*this, sql); }

Statement::Statement(Connection& c, const std::string& sql) : c_(c) {
  if (sqlite3_prepare_v2(c.db_, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
    c.fail("cannot prepare \"" + sql.substr(0, 80) + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) c_.fail("bind");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) c_.fail("bind");
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_, index, value.c_str(), int(value.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    c_.fail("bind");
  return *this;
}
Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) c_.fail("bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  c_.fail("statement failed");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::text(int column) const {
  const unsigned char* t = sqlite3_column_text(stmt_, column);
  return t ? std::string(reinterpret_cast<const char*>(t), std::size_t(sqlite3_column_bytes(stmt_, column)))
           : std::string();
}

Transaction::Transaction(Connection& c) : c_(c) { c_.execute("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (done_) return;
  try {
    c_.execute("ROLLBACK");
  } catch (...) {
    // Nothing to do: SQLite rolls back an open transaction when the connection closes.
  }
}

void Transaction::commit() {
  c_.execute("COMMIT");
  done_ = true;
}

}  // namespace soilunit::library
