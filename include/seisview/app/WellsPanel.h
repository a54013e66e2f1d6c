#pragma once
// The well store in the window: open one (an SQLite file, or a `postgresql://` connection
// string), its wells in a list with a check for the ones drawn in 3-D ("Show") and one for those
// the kriging dialog uses ("Krige"), and the formation tops of the selected well beneath. The
// store is read on the GUI thread (its queries take milliseconds); each well's record is read
// once, when first needed.

#include <QColor>
#include <QStringList>
#include <QWidget>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "seisview/scene/Wells.h"
#include "seisview/wells/WellStore.h"

class QLabel;
class QLineEdit;
class QPushButton;
class QStandardItem;
class QStandardItemModel;
class QTableWidget;
class QToolButton;
class QTreeView;

namespace seisview::app {

/// A store colour ("#rrggbb"); grey when it is not one.
QColor formationColour(const std::string& colour);

class WellsPanel : public QWidget {
    Q_OBJECT
  public:
    /// The list's columns.
    enum Column {
        NameColumn,
        ShowColumn,
        KrigeColumn,
        XColumn,
        YColumn,
        TopsColumn,
        FormationsColumn
    };

    explicit WellsPanel(QWidget* parent = nullptr);
    ~WellsPanel() override;

    /// Opens an existing store and lists its wells; on an error the message goes to a box and
    /// the store open before stays. Every well starts checked for kriging, none shown.
    bool openStore(const QString& location);
    /// The open store (shared with a kriging dialog that may outlive the next opening), or null.
    std::shared_ptr<wells::WellStore> store() const { return store_; }
    /// The location as it was given (the label shows it with any password hidden).
    QString location() const { return location_; }

    QStringList wellNames() const;
    QStringList shownWells() const;
    QStringList wellsToKrige() const;
    void setShown(const QString& name, bool shown);
    void setToKrige(const QString& name, bool krige);
    void setAllShown(bool shown);
    void setAllToKrige(bool krige);
    /// Whether the Show checks can be used (a kriged work area is open); `reason` becomes their
    /// tooltip when they cannot. The checks are kept either way.
    void setShowEnabled(bool enabled, const QString& reason = {});
    bool showEnabled() const { return showEnabled_; }

    void selectWell(const QString& name);
    QString selectedWell() const;
    /// The store's record of a well (read on first use), or null when the store has none.
    const wells::WellRecord* record(const QString& name);
    /// The formations' colours, by name.
    const std::map<std::string, QColor>& formationColours() const { return colours_; }

    QTreeView* wellList() const { return list_; }
    QStandardItemModel* wellModel() const { return model_; }
    /// The selected well's tops: colour, formation, top, base (depths below the collar).
    QTableWidget* topsTable() const { return tops_; }
    QLineEdit* locationEdit() const { return locationEdit_; }
    QLabel* storeLabel() const { return storeLabel_; }
    QPushButton* krigeButton() const { return krigeButton_; }

  signals:
    void storeOpened(const QString& location);
    /// A Show check changed (or the wells were listed anew).
    void shownChanged();
    /// The selected well (empty: none).
    void wellSelected(const QString& name);
    /// The Krige… button: the window opens the kriging dialog on the wells checked Krige.
    void krigeRequested();

  private:
    void showTops(const QString& name);
    void setAll(int column, bool checked);
    QStandardItem* itemOf(const QString& name, int column) const;
    void updateButtons();

    std::shared_ptr<wells::WellStore> store_;
    QString location_;
    std::map<std::string, QColor> colours_;
    std::map<std::string, std::optional<wells::WellRecord>> records_;
    bool showEnabled_ = true;
    QString showDisabledReason_;
    bool listing_ = false;  // item changes while (re)listing are not the user's
    QLineEdit* locationEdit_;
    QLabel* storeLabel_;
    QTreeView* list_;
    QStandardItemModel* model_;
    QLabel* wellLabel_;
    QTableWidget* tops_;
    QPushButton* krigeButton_;
    QList<QToolButton*> checkButtons_;
};

}  // namespace seisview::app
