#include "seisview/app/WorkAreaPanel.h"

#include <QColor>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <exception>

#include "seisview/app/ErrorMessage.h"
#include "seisview/app/WorkAreaText.h"
#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaCheck.h"

namespace seisview::app {

WorkAreaPanel::WorkAreaPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* folderRow = new QHBoxLayout;
    folderLabel_ = new QLabel(this);
    folderLabel_->setWordWrap(true);
    auto* chooseFolder = new QPushButton(tr("Folder…"), this);
    folderRow->addWidget(folderLabel_, 1);
    folderRow->addWidget(chooseFolder);
    layout->addLayout(folderRow);

    list_ = new QTreeWidget(this);
    list_->setObjectName("workAreaList");
    list_->setHeaderLabels({tr("Work area"), tr("Size"), tr("MB")});
    list_->headerItem()->setToolTip(
        1, tr("Inlines x crosslines x samples of a survey; x x y x z nodes of a kriged grid"));
    list_->setRootIsDecorated(false);
    list_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    layout->addWidget(list_, 2);
    info_ = new QLabel(this);
    info_->setObjectName("workAreaInfo");
    info_->setWordWrap(true);
    info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(info_);

    auto* buttons = new QHBoxLayout;
    auto* create = new QPushButton(tr("New…"), this);
    create->setToolTip(tr("Make a work area from a SEG-Y file"));
    auto* open = new QPushButton(tr("Open"), this);
    auto* remove = new QPushButton(tr("Delete"), this);
    auto* refreshButton = new QPushButton(tr("Refresh"), this);
    for (QPushButton* button : {create, open, remove, refreshButton}) {
        buttons->addWidget(button);
    }
    layout->addLayout(buttons);

    layout->addWidget(new QLabel(tr("Recent"), this));
    recentList_ = new QListWidget(this);
    recentList_->setObjectName("recentList");
    layout->addWidget(recentList_, 1);

    connect(chooseFolder, &QPushButton::clicked, this, [this] {
        const QString chosen =
            QFileDialog::getExistingDirectory(this, tr("Folder of work areas"), folder_);
        if (!chosen.isEmpty()) {
            setFolder(chosen);
        }
    });
    connect(create, &QPushButton::clicked, this, &WorkAreaPanel::createRequested);
    connect(open, &QPushButton::clicked, this, [this] {
        if (!selectedPath().isEmpty()) {
            emit openRequested(selectedPath());
        }
    });
    connect(list_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        info_->setText(item == nullptr ? QString() : item->data(0, Qt::UserRole + 1).toString());
    });
    connect(list_, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem* item) {
        emit openRequested(item->data(0, Qt::UserRole).toString());
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        if (!selectedPath().isEmpty()) {
            deleteWithQuestion(selectedPath());
        }
    });
    connect(refreshButton, &QPushButton::clicked, this, &WorkAreaPanel::refresh);
    connect(recentList_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
        emit openRequested(item->data(Qt::UserRole).toString());
    });
}

void WorkAreaPanel::setFolder(const QString& folder) {
    folder_ = folder;
    folderLabel_->setText(folder);
    refresh();
    emit folderChanged(folder);
}

void WorkAreaPanel::refresh() {
    list_->clear();
    info_->clear();
    if (folder_.isEmpty()) {
        return;
    }
    try {
        for (const std::string& folder : workarea::workAreaFolders(folder_.toStdString())) {
            const workarea::WorkAreaHealth health = workarea::checkWorkArea(folder);
            const QString path = QString::fromStdString(folder);
            auto* item = new QTreeWidgetItem(list_);
            item->setText(0, QFileInfo(path).fileName());
            item->setToolTip(0, path);
            item->setData(0, Qt::UserRole, path);
            item->setText(
                2, QString::number(static_cast<double>(workarea::workAreaBytes(folder)) / 1e6, 'f',
                                   1));
            QString description;
            if (health.manifest) {
                const workarea::Manifest& m = *health.manifest;
                const bool kriged = m.kind == workarea::WorkAreaKind::Kriged;
                item->setText(1, workAreaSize(m) + (kriged ? tr(" grid") : QString()));
                description = describeWorkArea(m);
            }
            if (!health.healthy()) {
                // Listed, marked and explained: opening it is refused with the same words.
                item->setText(1, tr("damaged"));
                for (int column = 0; column < 3; ++column) {
                    item->setForeground(column, QColor(180, 30, 30));
                }
                QStringList problems;
                for (const workarea::WorkAreaProblem& p : health.problems) {
                    problems << QString::fromStdString(health.shownName(p) + ": " + p.what);
                }
                item->setToolTip(1, problems.join("\n"));
                description = tr("Damaged, not opened:\n%1").arg(problems.join("\n")) +
                              (description.isEmpty() ? QString() : "\n\n" + description);
            }
            item->setData(0, Qt::UserRole + 1, description);
        }
    } catch (const std::exception& e) {
        auto* item = new QTreeWidgetItem(list_);
        item->setText(0, messageOf(e));
        item->setFlags(Qt::NoItemFlags);
    }
}

QStringList WorkAreaPanel::listed() const {
    QStringList paths;
    for (int i = 0; i < list_->topLevelItemCount(); ++i) {
        const QString path = list_->topLevelItem(i)->data(0, Qt::UserRole).toString();
        if (!path.isEmpty()) {
            paths << path;
        }
    }
    return paths;
}

void WorkAreaPanel::select(const QString& path) {
    for (int i = 0; i < list_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* item = list_->topLevelItem(i);
        if (QFileInfo(item->data(0, Qt::UserRole).toString()) == QFileInfo(path)) {
            list_->setCurrentItem(item);
            return;
        }
    }
}

QString WorkAreaPanel::selectedPath() const {
    const QTreeWidgetItem* item = list_->currentItem();
    return item == nullptr ? QString() : item->data(0, Qt::UserRole).toString();
}

void WorkAreaPanel::setRecent(const QStringList& paths) {
    recent_ = paths.mid(0, kRecentCount);
    recentList_->clear();
    for (const QString& path : recent_) {
        auto* item = new QListWidgetItem(QFileInfo(path).fileName(), recentList_);
        item->setToolTip(path);
        item->setData(Qt::UserRole, path);
    }
}

void WorkAreaPanel::addRecent(const QString& path) {
    QStringList paths = recent_;
    paths.removeAll(path);
    paths.prepend(path);
    setRecent(paths);
    emit recentChanged(recent_);
}

void WorkAreaPanel::deleteWithQuestion(const QString& path) {
    askYesNo(this, tr("Delete work area"),
             tr("Delete the work area %1 and all its files? The SEG-Y file it was made from is "
                "kept.")
                 .arg(path),
             [this, path] {
                 emit aboutToDelete(path);
                 try {
                     workarea::deleteWorkArea(path.toStdString());
                 } catch (const std::exception& e) {
                     showError(this, tr("Delete"), messageOf(e));
                     return;
                 }
                 QStringList paths = recent_;
                 paths.removeAll(path);
                 setRecent(paths);
                 emit recentChanged(recent_);
                 refresh();
                 emit deleted(path);
             });
}

}  // namespace seisview::app
