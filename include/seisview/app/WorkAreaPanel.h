#pragma once
// The work area manager: the work areas in a folder (list, open, delete, with a question first),
// seismic and kriged alike, what the selected one holds (its survey or grid, a kriged one's
// method, arrays and formations), the recently opened ones, and the way to make a new one from a
// SEG-Y file.

#include <QStringList>
#include <QWidget>

class QLabel;
class QListWidget;
class QTreeWidget;

namespace seisview::app {

class WorkAreaPanel : public QWidget {
    Q_OBJECT
  public:
    explicit WorkAreaPanel(QWidget* parent = nullptr);

    /// Lists the work areas under `folder`; a folder that cannot be read is reported in the list.
    void setFolder(const QString& folder);
    QString folder() const { return folder_; }
    void refresh();
    /// The paths listed, in order.
    QStringList listed() const;
    /// Selects the listed work area at `path` (its info shows), if listed.
    void select(const QString& path);

    /// Most recent first, at most kRecentCount.
    void setRecent(const QStringList& paths);
    QStringList recent() const { return recent_; }
    void addRecent(const QString& path);
    static constexpr int kRecentCount = 8;

    /// Asks first, then deletes the work area and lists the folder again.
    void deleteWithQuestion(const QString& path);

    QTreeWidget* list() const { return list_; }
    /// What the selected work area holds (WorkAreaText's describeWorkArea).
    QLabel* info() const { return info_; }

  signals:
    void openRequested(const QString& workArea);
    void createRequested();
    void recentChanged(const QStringList& paths);
    void folderChanged(const QString& folder);
    /// Just before its files go: what writes into it (a cache being built) stops first.
    void aboutToDelete(const QString& workArea);
    void deleted(const QString& workArea);

  private:
    QString selectedPath() const;

    QString folder_;
    QStringList recent_;
    QLabel* folderLabel_;
    QTreeWidget* list_;
    QLabel* info_;
    QListWidget* recentList_;
};

}  // namespace seisview::app
