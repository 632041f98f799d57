#include "librarian/library/library_database.h"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>

#include "librarian/common/error.h"
#include "librarian/lcc/shelf_key.h"

namespace librarian::library {
namespace {

constexpr const char* kSchemaName = "librarian-library";
constexpr const char* kSchemaVersion = "3";

constexpr const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE bookcases(
  id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL, building TEXT NOT NULL, floor TEXT NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, yaw REAL NOT NULL, modules INTEGER NOT NULL, shelves INTEGER NOT NULL,
  first_call_number TEXT, first_key TEXT);
CREATE TABLE catalog(
  id INTEGER PRIMARY KEY, title TEXT NOT NULL, title_folded TEXT NOT NULL, author TEXT NOT NULL,
  call_number TEXT NOT NULL, shelf_key TEXT NOT NULL, home_bookcase TEXT REFERENCES bookcases(id));
CREATE INDEX catalog_by_title ON catalog(title_folded);
CREATE INDEX catalog_by_key ON catalog(shelf_key);
CREATE TABLE observations(
  id INTEGER PRIMARY KEY, bookcase TEXT NOT NULL REFERENCES bookcases(id), module INTEGER NOT NULL,
  shelf INTEGER NOT NULL, call_number TEXT NOT NULL, shelf_key TEXT NOT NULL, seen_at REAL NOT NULL, position REAL);
CREATE INDEX observations_by_shelf ON observations(bookcase, module, shelf);
)sql";

std::string fold_title(const std::string& title) {
  const auto first = title.find_first_not_of(" \t");
  const auto last = title.find_last_not_of(" \t");
  std::string folded = first == std::string::npos ? "" : title.substr(first, last - first + 1);
  std::transform(folded.begin(), folded.end(), folded.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return folded;
}

std::string column_text(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  return text ? reinterpret_cast<const char*>(text) : "";
}

}  // namespace

// a prepared statement, finalized with its owner
struct LibraryDatabase::Statement {
  Statement(sqlite3* db, const char* sql, const std::filesystem::path& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement, nullptr) != SQLITE_OK) {
      throw RuntimeError(path.string() + ": " + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(statement); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, const std::string& value) {
    sqlite3_bind_text(statement, index, value.c_str(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int index, double value) {
    sqlite3_bind_double(statement, index, value);
    return *this;
  }
  Statement& bind(int index, int value) {
    sqlite3_bind_int(statement, index, value);
    return *this;
  }
  Statement& bind_null(int index) {
    sqlite3_bind_null(statement, index);
    return *this;
  }
  /// true while there is a row
  bool step() {
    const int status = sqlite3_step(statement);
    if (status == SQLITE_ROW) return true;
    if (status == SQLITE_DONE) return false;
    throw RuntimeError(path_.string() + ": " + sqlite3_errmsg(db_));
  }
  void run() {
    step();
    sqlite3_reset(statement);
    sqlite3_clear_bindings(statement);
  }

  sqlite3_stmt* statement = nullptr;

 private:
  sqlite3* db_;
  const std::filesystem::path& path_;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back unless committed
class LibraryDatabase::Transaction {
 public:
  explicit Transaction(const LibraryDatabase& db) : db_(db) { db_.execute("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_.db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    db_.execute("COMMIT");
    committed_ = true;
  }

 private:
  const LibraryDatabase& db_;
  bool committed_ = false;
};

LibraryDatabase::LibraryDatabase(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}

LibraryDatabase::LibraryDatabase(LibraryDatabase&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

LibraryDatabase& LibraryDatabase::operator=(LibraryDatabase&& other) noexcept {
  if (this != &other) {
    if (db_ != nullptr) sqlite3_close(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

LibraryDatabase::~LibraryDatabase() {
  if (db_ != nullptr) sqlite3_close(db_);
}

void LibraryDatabase::execute(const char* sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string reason = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw RuntimeError(path_.string() + ": " + reason);
  }
}

LibraryDatabase LibraryDatabase::create(const std::filesystem::path& path, const LibraryDescription& library) {
  if (std::filesystem::exists(path)) throw InputError(path.string() + ": a file is already there; not overwriting it");
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string reason = handle ? sqlite3_errmsg(handle) : "out of memory";
    sqlite3_close(handle);
    throw InputError(path.string() + ": cannot create the library database: " + reason);
  }
  LibraryDatabase db(handle, path);
  try {
    db.execute("PRAGMA foreign_keys = ON");
    sqlite3_busy_timeout(handle, 5000);
    Transaction transaction(db);
    db.execute(kSchema);
    Statement meta(db.db_, "INSERT INTO meta(key, value) VALUES(?, ?)", db.path_);
    meta.bind(1, std::string("schema")).bind(2, std::string(kSchemaName)).run();
    meta.bind(1, std::string("version")).bind(2, std::string(kSchemaVersion)).run();
    meta.bind(1, std::string("name")).bind(2, library.name).run();
    Statement insert(db.db_,
                     "INSERT INTO bookcases(id, ordinal, building, floor, x, y, yaw, modules, shelves, "
                     "first_call_number, first_key) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     db.path_);
    int ordinal = 0;
    for (const auto& placed : library.bookcases()) {
      const Bookcase& b = *placed.bookcase;
      insert.bind(1, b.id).bind(2, ordinal++).bind(3, placed.building->id).bind(4, placed.floor->id);
      insert.bind(5, b.pose.x).bind(6, b.pose.y).bind(7, b.pose.yaw).bind(8, b.modules).bind(9, b.shelves);
      if (b.first_call_number) {
        const lcc::CallNumber first = lcc::parse_or_throw(*b.first_call_number);
        insert.bind(10, first.canonical()).bind(11, lcc::shelf_key(first));
      } else {
        insert.bind_null(10).bind_null(11);
      }
      insert.run();
    }
    transaction.commit();
  } catch (...) {
    db = LibraryDatabase(nullptr, path);
    std::filesystem::remove(path);
    throw;
  }
  return db;
}

LibraryDatabase LibraryDatabase::open(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no such library database");
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string reason = handle ? sqlite3_errmsg(handle) : "out of memory";
    sqlite3_close(handle);
    throw InputError(path.string() + ": cannot open the library database: " + reason);
  }
  LibraryDatabase db(handle, path);
  // the first read tells a non-database from a database, then the schema tells ours
  sqlite3_stmt* check = nullptr;
  const int prepared = sqlite3_prepare_v2(handle, "SELECT value FROM meta WHERE key = 'schema'", -1, &check, nullptr);
  std::string schema;
  if (prepared == SQLITE_OK && sqlite3_step(check) == SQLITE_ROW) schema = column_text(check, 0);
  const int error = sqlite3_errcode(handle);
  sqlite3_finalize(check);
  if (error == SQLITE_NOTADB || error == SQLITE_CORRUPT) {
    throw InputError(path.string() + ": not an SQLite database, or a corrupt one (" + sqlite3_errstr(error) + ")");
  }
  if (schema != kSchemaName) throw InputError(path.string() + ": an SQLite file, but not a librarian library database");
  Statement version(handle, "SELECT value FROM meta WHERE key = 'version'", db.path_);
  const std::string found_version = version.step() ? column_text(version.statement, 0) : "";
  sqlite3_reset(version.statement);
  if (found_version == "2") {
    db.migrate_from_version_2();
  } else if (found_version != kSchemaVersion) {
    throw InputError(path.string() +
                     ": library database of another schema version (this program reads versions 2 and " +
                     kSchemaVersion + ")");
  }
  Statement quick_check(handle, "PRAGMA quick_check", db.path_);
  if (!quick_check.step() || column_text(quick_check.statement, 0) != "ok") {
    throw InputError(path.string() +
                     ": the library database is corrupt (quick_check: " + column_text(quick_check.statement, 0) + ")");
  }
  db.execute("PRAGMA foreign_keys = ON");
  // another process writing: wait for it rather than fail at once
  sqlite3_busy_timeout(handle, 5000);
  return db;
}

void LibraryDatabase::migrate_from_version_2() {
  // version 3 adds where along the shelf a code was seen; older observations have no place
  Transaction transaction(*this);
  execute("ALTER TABLE observations ADD COLUMN position REAL");
  execute("UPDATE meta SET value = '3' WHERE key = 'version'");
  transaction.commit();
}

std::optional<std::string> LibraryDatabase::first_call_number(const std::string& bookcase) const {
  Statement query(db_, "SELECT first_call_number FROM bookcases WHERE id = ?", path_);
  query.bind(1, bookcase);
  if (!query.step()) throw InputError(path_.string() + ": no bookcase '" + bookcase + "'");
  if (sqlite3_column_type(query.statement, 0) == SQLITE_NULL) return std::nullopt;
  return column_text(query.statement, 0);
}

bool LibraryDatabase::has_bookcase(const std::string& id) const {
  Statement query(db_, "SELECT 1 FROM bookcases WHERE id = ?", path_);
  query.bind(1, id);
  return query.step();
}

void LibraryDatabase::add_to_catalog(const std::vector<CatalogEntry>& entries) {
  Transaction transaction(*this);
  Statement insert(db_,
                   "INSERT INTO catalog(title, title_folded, author, call_number, shelf_key, home_bookcase) "
                   "VALUES(?, ?, ?, ?, ?, ?)",
                   path_);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const CatalogEntry& entry = entries[i];
    const lcc::ParseResult parsed = lcc::parse(entry.call_number);
    if (!parsed.ok()) {
      throw InputError("catalog entry " + std::to_string(i + 1) + " ('" + entry.title + "'): call number '" +
                       entry.call_number + "': " + parsed.error.reason);
    }
    if (!entry.home_bookcase.empty() && !has_bookcase(entry.home_bookcase)) {
      throw InputError("catalog entry " + std::to_string(i + 1) + " ('" + entry.title + "'): no bookcase '" +
                       entry.home_bookcase + "'");
    }
    insert.bind(1, entry.title).bind(2, fold_title(entry.title)).bind(3, entry.author);
    insert.bind(4, parsed.value->canonical()).bind(5, lcc::shelf_key(*parsed.value));
    if (entry.home_bookcase.empty()) {
      insert.bind_null(6);
    } else {
      insert.bind(6, entry.home_bookcase);
    }
    insert.run();
  }
  transaction.commit();
}

std::vector<CatalogEntry> LibraryDatabase::find_title(const std::string& title) const {
  Statement query(db_,
                  "SELECT title, author, call_number, COALESCE(home_bookcase, '') FROM catalog "
                  "WHERE title_folded = ? ORDER BY shelf_key",
                  path_);
  query.bind(1, fold_title(title));
  std::vector<CatalogEntry> found;
  while (query.step()) {
    found.push_back({column_text(query.statement, 0), column_text(query.statement, 1), column_text(query.statement, 2),
                     column_text(query.statement, 3)});
  }
  return found;
}

std::optional<CatalogEntry> LibraryDatabase::find_call_number(const lcc::CallNumber& number) const {
  Statement query(
      db_, "SELECT title, author, call_number, COALESCE(home_bookcase, '') FROM catalog WHERE shelf_key = ?", path_);
  query.bind(1, lcc::shelf_key(number));
  if (!query.step()) return std::nullopt;
  return CatalogEntry{column_text(query.statement, 0), column_text(query.statement, 1), column_text(query.statement, 2),
                      column_text(query.statement, 3)};
}

std::size_t LibraryDatabase::catalog_size() const {
  Statement query(db_, "SELECT COUNT(*) FROM catalog", path_);
  query.step();
  return static_cast<std::size_t>(sqlite3_column_int64(query.statement, 0));
}

std::optional<BookcaseLocation> LibraryDatabase::locate(const lcc::CallNumber& number) const {
  // bookcases stand in call-number order: the target's is the last whose first code is not after it
  Statement query(db_,
                  "SELECT id, building, floor, x, y, yaw, first_call_number FROM bookcases "
                  "WHERE first_key IS NOT NULL AND first_key <= ? ORDER BY first_key DESC, ordinal DESC LIMIT 1",
                  path_);
  query.bind(1, lcc::shelf_key(number));
  if (!query.step()) return std::nullopt;
  BookcaseLocation location;
  location.bookcase = column_text(query.statement, 0);
  location.building = column_text(query.statement, 1);
  location.floor = column_text(query.statement, 2);
  location.pose = {sqlite3_column_double(query.statement, 3), sqlite3_column_double(query.statement, 4),
                   sqlite3_column_double(query.statement, 5)};
  location.first_call_number = column_text(query.statement, 6);
  return location;
}

void LibraryDatabase::set_first_call_number(const std::string& bookcase, const lcc::CallNumber& number) {
  Transaction transaction(*this);
  Statement update(db_, "UPDATE bookcases SET first_call_number = ?, first_key = ? WHERE id = ?", path_);
  update.bind(1, number.canonical()).bind(2, lcc::shelf_key(number)).bind(3, bookcase);
  update.run();
  if (sqlite3_changes(db_) != 1) throw InputError(path_.string() + ": no bookcase '" + bookcase + "'");
  transaction.commit();
}

void LibraryDatabase::record_observations(const std::vector<Observation>& observations) {
  Transaction transaction(*this);
  Statement insert(db_,
                   "INSERT INTO observations(bookcase, module, shelf, call_number, shelf_key, seen_at, position) "
                   "VALUES(?, ?, ?, ?, ?, ?, ?)",
                   path_);
  Statement size(db_, "SELECT modules, shelves FROM bookcases WHERE id = ?", path_);
  for (const Observation& o : observations) {
    size.bind(1, o.bookcase);
    if (!size.step()) throw InputError(path_.string() + ": observation of unknown bookcase '" + o.bookcase + "'");
    const int modules = sqlite3_column_int(size.statement, 0), shelves = sqlite3_column_int(size.statement, 1);
    sqlite3_reset(size.statement);
    if (o.module < 0 || o.module >= modules || o.shelf < 0 || o.shelf >= shelves) {
      throw InputError(path_.string() + ": bookcase '" + o.bookcase + "' has no module " + std::to_string(o.module) +
                       ", shelf " + std::to_string(o.shelf));
    }
    const lcc::CallNumber number = lcc::parse_or_throw(o.call_number);
    insert.bind(1, o.bookcase).bind(2, o.module).bind(3, o.shelf).bind(4, number.canonical());
    insert.bind(5, lcc::shelf_key(number)).bind(6, o.seen_at);
    if (o.position) {
      insert.bind(7, *o.position);
    } else {
      insert.bind_null(7);
    }
    insert.run();
  }
  transaction.commit();
}

std::vector<Observation> LibraryDatabase::observations(const std::string& bookcase, int module, int shelf) const {
  Statement query(
      db_,
      "SELECT call_number, seen_at, position FROM observations WHERE bookcase = ? AND module = ? AND shelf = ? "
      "ORDER BY seen_at, id",
      path_);
  query.bind(1, bookcase).bind(2, module).bind(3, shelf);
  std::vector<Observation> seen;
  while (query.step()) {
    Observation o{bookcase, module, shelf, column_text(query.statement, 0), sqlite3_column_double(query.statement, 1)};
    if (sqlite3_column_type(query.statement, 2) != SQLITE_NULL) o.position = sqlite3_column_double(query.statement, 2);
    seen.push_back(std::move(o));
  }
  return seen;
}

}  // namespace librarian::library
