#include "seisview/app/WellsPanel.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QToolButton>
#include <QTreeView>
#include <QVBoxLayout>
#include <exception>

#include "seisview/app/ErrorMessage.h"

namespace seisview::app {
namespace {

constexpr int kNameRole = Qt::UserRole;      // on the name item: the well's name
constexpr int kSortRole = Qt::UserRole + 1;  // numbers sort as numbers
const QColor kUnknownColour(200, 200, 200);  // scene::WellDisplay's default

QString joined(const std::vector<std::string>& names) {
    QStringList list;
    for (const std::string& name : names) {
        list << QString::fromStdString(name);
    }
    return list.join(", ");
}

}  // namespace

QColor formationColour(const std::string& colour) {
    const QColor parsed(QString::fromStdString(colour));
    return colour.size() == 7 && colour[0] == '#' && parsed.isValid() ? parsed : kUnknownColour;
}

WellsPanel::WellsPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("wellsPanel");
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);

    // Small buttons and labels that never widen the dock: it shares the left side of the window
    // with the work areas, a few hundred pixels.
    auto* storeRow = new QHBoxLayout;
    locationEdit_ = new QLineEdit(this);
    locationEdit_->setObjectName("wellStoreEdit");
    locationEdit_->setPlaceholderText(tr("store.sqlite or postgresql://user@host/db"));
    locationEdit_->setToolTip(
        tr("An SQLite well store, or a PostgreSQL connection string (postgresql://...); "
           "a password is better kept in ~/.pgpass than here"));
    auto* openButton = new QToolButton(this);
    openButton->setObjectName("openWellStoreButton");
    openButton->setText(tr("Open"));
    openButton->setToolTip(tr("Open the store named on the left"));
    auto* browse = new QToolButton(this);
    browse->setObjectName("browseWellStoreButton");
    browse->setText(tr("…"));
    browse->setToolTip(tr("Choose an SQLite well store"));
    storeRow->addWidget(locationEdit_, 1);
    storeRow->addWidget(openButton);
    storeRow->addWidget(browse);
    layout->addLayout(storeRow);
    storeLabel_ = new QLabel(tr("No well store open"), this);
    storeLabel_->setObjectName("wellStoreLabel");
    storeLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    storeLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(storeLabel_);

    model_ = new QStandardItemModel(0, 7, this);
    model_->setHorizontalHeaderLabels(
        {tr("Well"), tr("Show"), tr("Krige"), tr("X"), tr("Y"), tr("Tops"), tr("Formations")});
    model_->horizontalHeaderItem(ShowColumn)->setToolTip(tr("Draw the well in the 3-D view"));
    model_->horizontalHeaderItem(KrigeColumn)
        ->setToolTip(tr("Use the well's tops or values in the kriging dialog"));
    model_->setSortRole(kSortRole);
    list_ = new QTreeView(this);
    list_->setObjectName("wellList");
    list_->setModel(model_);
    list_->setRootIsDecorated(false);
    list_->setUniformRowHeights(true);
    list_->setSelectionMode(QAbstractItemView::SingleSelection);
    list_->setSelectionBehavior(QAbstractItemView::SelectRows);
    list_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    list_->setSortingEnabled(true);
    list_->sortByColumn(NameColumn, Qt::AscendingOrder);
    list_->header()->setStretchLastSection(true);
    layout->addWidget(list_, 3);

    auto* checkRow = new QHBoxLayout;
    checkRow->setSpacing(2);
    const std::pair<int, QString> groups[] = {{ShowColumn, tr("Show")}, {KrigeColumn, tr("Krige")}};
    for (const auto& [column, title] : groups) {
        checkRow->addWidget(new QLabel(title, this));
        for (const bool all : {true, false}) {
            auto* button = new QToolButton(this);
            button->setText(all ? tr("all") : tr("none"));
            button->setObjectName(QString("%1%2Button")
                                      .arg(column == ShowColumn ? "show" : "krige")
                                      .arg(all ? "All" : "None"));
            connect(button, &QToolButton::clicked, this,
                    [this, column = column, all] { setAll(column, all); });
            checkRow->addWidget(button);
            checkButtons_ << button;
        }
        checkRow->addSpacing(8);
    }
    checkRow->addStretch(1);
    krigeButton_ = new QPushButton(tr("Krige…"), this);
    krigeButton_->setObjectName("krigeButton");
    krigeButton_->setToolTip(tr("Interpolate the wells checked Krige onto a grid"));
    checkRow->addWidget(krigeButton_);
    layout->addLayout(checkRow);

    wellLabel_ = new QLabel(this);
    wellLabel_->setObjectName("wellInfo");
    wellLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    wellLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(wellLabel_);
    tops_ = new QTableWidget(0, 4, this);
    tops_->setObjectName("wellTopsTable");
    tops_->setHorizontalHeaderLabels({QString(), tr("Formation"), tr("Top"), tr("Base")});
    tops_->horizontalHeaderItem(2)->setToolTip(tr("Depth below the collar"));
    tops_->horizontalHeaderItem(3)->setToolTip(tr("Depth below the collar"));
    tops_->verticalHeader()->hide();
    tops_->verticalHeader()->setDefaultSectionSize(tops_->fontMetrics().height() + 6);
    tops_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    tops_->setSelectionBehavior(QAbstractItemView::SelectRows);
    tops_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Fixed);
    tops_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    tops_->setColumnWidth(0, 22);
    layout->addWidget(tops_, 2);

    const auto openTyped = [this] {
        const QString typed = locationEdit_->text().trimmed();
        if (!typed.isEmpty()) {
            openStore(typed);
        }
    };
    connect(openButton, &QToolButton::clicked, this, openTyped);
    connect(locationEdit_, &QLineEdit::returnPressed, this, openTyped);
    connect(browse, &QToolButton::clicked, this, [this] {
        const QString current = locationEdit_->text();
        const QString start = wells::isPostgresLocation(current.toStdString())
                                  ? QString()
                                  : QFileInfo(current).absolutePath();
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open well store"), start,
            tr("Well stores (*.sqlite *.sqlite3 *.db);;All files (*)"));
        if (!path.isEmpty()) {
            openStore(path);
        }
    });
    connect(model_, &QStandardItemModel::itemChanged, this, [this](QStandardItem* item) {
        if (listing_) {
            return;
        }
        if (item->column() == ShowColumn || item->column() == KrigeColumn) {
            const QSignalBlocker block(model_);  // the sort key is no change of the user's
            item->setData(item->checkState() == Qt::Checked ? 1 : 0, kSortRole);
        }
        if (item->column() == ShowColumn) {
            emit shownChanged();
        } else if (item->column() == KrigeColumn) {
            updateButtons();
        }
    });
    connect(list_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
            [this](const QModelIndex& current) {
                const QString name =
                    current.isValid()
                        ? model_->item(current.row(), NameColumn)->data(kNameRole).toString()
                        : QString();
                showTops(name);
                emit wellSelected(name);
            });
    connect(krigeButton_, &QPushButton::clicked, this, &WellsPanel::krigeRequested);
    updateButtons();
}

WellsPanel::~WellsPanel() = default;

bool WellsPanel::openStore(const QString& location) {
    std::shared_ptr<wells::WellStore> opened;
    std::vector<wells::WellSummary> summaries;
    std::vector<wells::FormationRecord> formations;
    try {
        // An existing store only: a mistyped path must not leave an empty new store behind.
        opened = wells::WellStore::openExisting(location.toStdString());
        summaries = opened->wells();
        formations = opened->formations();
    } catch (const std::exception& e) {
        showError(this, tr("Open well store"), messageOf(e));
        return false;
    }
    store_ = std::move(opened);
    location_ = location;
    records_.clear();
    colours_.clear();
    for (const wells::FormationRecord& f : formations) {
        colours_[f.name] = formationColour(f.colour);
    }
    locationEdit_->setText(location);
    storeLabel_->setText(tr("%1: %2 wells, %3 formations")
                             .arg(QString::fromStdString(store_->location()))
                             .arg(summaries.size())
                             .arg(formations.size()));
    storeLabel_->setToolTip(tr("%1\nSchema version %2, %3")
                                .arg(storeLabel_->text())
                                .arg(store_->schemaVersion())
                                .arg(store_->postgres() ? tr("PostgreSQL") : tr("SQLite")));

    listing_ = true;
    model_->removeRows(0, model_->rowCount());
    list_->setSortingEnabled(false);  // rows go in as the store lists them (by name)
    for (const wells::WellSummary& summary : summaries) {
        const wells::WellHeader& h = summary.header;
        const QString name = QString::fromStdString(h.name);
        auto* nameItem = new QStandardItem(name);
        nameItem->setData(name, kNameRole);
        nameItem->setData(name, kSortRole);
        nameItem->setToolTip(h.elevation ? tr("%1: collar at %2").arg(name).arg(*h.elevation)
                                         : tr("%1: no elevation (not placed in z)").arg(name));
        QList<QStandardItem*> row{nameItem};
        for (const bool checked : {false, true}) {  // Show, Krige
            auto* check = new QStandardItem;
            check->setCheckable(true);
            check->setCheckState(checked ? Qt::Checked : Qt::Unchecked);
            check->setData(checked ? 1 : 0, kSortRole);
            row << check;
        }
        const auto number = [](double value, int decimals) {
            auto* item = new QStandardItem(QString::number(value, 'f', decimals));
            item->setData(value, kSortRole);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            return item;
        };
        row << number(h.x, 1) << number(h.y, 1) << number(static_cast<double>(summary.tops), 0);
        auto* formationsItem = new QStandardItem(joined(summary.formations));
        formationsItem->setData(formationsItem->text(), kSortRole);
        formationsItem->setToolTip(formationsItem->text());
        row << formationsItem;
        model_->appendRow(row);
    }
    list_->setSortingEnabled(true);
    list_->sortByColumn(NameColumn, Qt::AscendingOrder);
    listing_ = false;
    for (int c = NameColumn; c <= TopsColumn; ++c) {
        list_->resizeColumnToContents(c);
    }
    setShowEnabled(showEnabled_, showDisabledReason_);
    showTops({});
    updateButtons();
    emit storeOpened(location);
    emit shownChanged();
    return true;
}

QStandardItem* WellsPanel::itemOf(const QString& name, int column) const {
    for (int row = 0; row < model_->rowCount(); ++row) {
        if (model_->item(row, NameColumn)->data(kNameRole).toString() == name) {
            return model_->item(row, column);
        }
    }
    return nullptr;
}

QStringList WellsPanel::wellNames() const {
    QStringList names;
    for (int row = 0; row < model_->rowCount(); ++row) {
        names << model_->item(row, NameColumn)->data(kNameRole).toString();
    }
    return names;
}

QStringList WellsPanel::shownWells() const {
    QStringList names;
    for (int row = 0; row < model_->rowCount(); ++row) {
        if (model_->item(row, ShowColumn)->checkState() == Qt::Checked) {
            names << model_->item(row, NameColumn)->data(kNameRole).toString();
        }
    }
    return names;
}

QStringList WellsPanel::wellsToKrige() const {
    QStringList names;
    for (int row = 0; row < model_->rowCount(); ++row) {
        if (model_->item(row, KrigeColumn)->checkState() == Qt::Checked) {
            names << model_->item(row, NameColumn)->data(kNameRole).toString();
        }
    }
    return names;
}

void WellsPanel::setShown(const QString& name, bool shown) {
    if (QStandardItem* item = itemOf(name, ShowColumn)) {
        item->setCheckState(shown ? Qt::Checked : Qt::Unchecked);
    }
}

void WellsPanel::setToKrige(const QString& name, bool krige) {
    if (QStandardItem* item = itemOf(name, KrigeColumn)) {
        item->setCheckState(krige ? Qt::Checked : Qt::Unchecked);
    }
}

void WellsPanel::setAllShown(bool shown) {
    setAll(ShowColumn, shown);
}

void WellsPanel::setAllToKrige(bool krige) {
    setAll(KrigeColumn, krige);
}

void WellsPanel::setAll(int column, bool checked) {
    if (column == ShowColumn && !showEnabled_) {
        return;
    }
    // One change for the window, not one per well (each would redraw the scene).
    listing_ = true;
    for (int row = 0; row < model_->rowCount(); ++row) {
        QStandardItem* item = model_->item(row, column);
        item->setCheckState(checked ? Qt::Checked : Qt::Unchecked);
        item->setData(checked ? 1 : 0, kSortRole);
    }
    listing_ = false;
    if (column == ShowColumn) {
        emit shownChanged();
    }
    updateButtons();
}

void WellsPanel::setShowEnabled(bool enabled, const QString& reason) {
    showEnabled_ = enabled;
    showDisabledReason_ = enabled ? QString() : reason;
    const QString tip = enabled ? tr("Draw the well in the 3-D view") : reason;
    listing_ = true;
    for (int row = 0; row < model_->rowCount(); ++row) {
        QStandardItem* item = model_->item(row, ShowColumn);
        item->setEnabled(enabled);
        item->setToolTip(tip);
    }
    listing_ = false;
    model_->horizontalHeaderItem(ShowColumn)->setToolTip(tip);
    updateButtons();
}

void WellsPanel::updateButtons() {
    const bool any = model_->rowCount() > 0;
    for (QToolButton* button : checkButtons_) {
        const bool show = button->objectName().startsWith("show");
        button->setEnabled(any && (!show || showEnabled_));
        if (show) {
            button->setToolTip(showEnabled_ ? QString() : showDisabledReason_);
        }
    }
    krigeButton_->setEnabled(!wellsToKrige().isEmpty());
}

void WellsPanel::selectWell(const QString& name) {
    if (QStandardItem* item = itemOf(name, NameColumn)) {
        list_->setCurrentIndex(item->index());
    }
}

QString WellsPanel::selectedWell() const {
    const QModelIndex current = list_->currentIndex();
    return current.isValid() ? model_->item(current.row(), NameColumn)->data(kNameRole).toString()
                             : QString();
}

const wells::WellRecord* WellsPanel::record(const QString& name) {
    if (store_ == nullptr || name.isEmpty()) {
        return nullptr;
    }
    const std::string key = name.toStdString();
    auto found = records_.find(key);
    if (found == records_.end()) {
        std::optional<wells::WellRecord> read;
        try {
            read = store_->well(key);
        } catch (const std::exception& e) {
            // A server gone away: say so once, and treat the well as unknown until reopened.
            showError(this, tr("Well store"), messageOf(e));
        }
        found = records_.emplace(key, std::move(read)).first;
    }
    return found->second ? &*found->second : nullptr;
}

void WellsPanel::showTops(const QString& name) {
    tops_->setRowCount(0);
    const wells::WellRecord* well = record(name);
    if (well == nullptr) {
        wellLabel_->clear();
        return;
    }
    const wells::WellHeader& h = well->header;
    QStringList parts{tr("%1 at %2, %3").arg(name).arg(h.x, 0, 'f', 1).arg(h.y, 0, 'f', 1)};
    parts << (h.elevation ? tr("collar %1").arg(*h.elevation, 0, 'f', 1) : tr("no elevation"));
    if (h.totalDepth) {
        parts << tr("total depth %1").arg(*h.totalDepth, 0, 'f', 1);
    }
    if (!h.crs.empty()) {
        parts << QString::fromStdString(h.crs);
    }
    wellLabel_->setText(parts.join("; "));
    wellLabel_->setToolTip(wellLabel_->text());
    tops_->setRowCount(static_cast<int>(well->tops.size()));
    for (int row = 0; row < tops_->rowCount(); ++row) {
        const wells::TopRecord& top = well->tops[static_cast<std::size_t>(row)];
        const auto found = colours_.find(top.formation);
        const QColor colour = found != colours_.end() ? found->second : kUnknownColour;
        auto* swatch = new QTableWidgetItem;
        swatch->setBackground(colour);
        swatch->setData(Qt::UserRole, colour);
        swatch->setToolTip(colour.name());
        tops_->setItem(row, 0, swatch);
        tops_->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(top.formation)));
        auto* topItem = new QTableWidgetItem(QString::number(top.top, 'f', 1));
        topItem->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        tops_->setItem(row, 2, topItem);
        auto* baseItem =
            new QTableWidgetItem(top.base ? QString::number(*top.base, 'f', 1) : tr("–"));
        baseItem->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        tops_->setItem(row, 3, baseItem);
    }
    tops_->resizeColumnToContents(2);
    tops_->resizeColumnToContents(3);
}

}  // namespace seisview::app
