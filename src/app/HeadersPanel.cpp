#include "seisview/app/HeadersPanel.h"

#include <QFontDatabase>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

namespace seisview::app {
namespace {

QString valueText(const segy::FieldValue& value) {
    if (value.isFloat()) {
        return QString::number(value.d, 'g', 15);
    }
    return value.isSigned() ? QString::number(value.i) : QString::number(value.u);
}

QTableWidget* makeFieldTable(QWidget* parent) {
    auto* table = new QTableWidget(0, 4, parent);
    table->setHorizontalHeaderLabels({QObject::tr("Byte"), QObject::tr("Name"),
                                      QObject::tr("Value"), QObject::tr("Description")});
    table->verticalHeader()->setVisible(false);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->horizontalHeader()->setStretchLastSection(true);
    return table;
}

template <typename Read>
void fillFields(QTableWidget* table, const std::vector<segy::HeaderField>& fields, Read read) {
    table->setRowCount(static_cast<int>(fields.size()));
    for (int row = 0; row < static_cast<int>(fields.size()); ++row) {
        const segy::HeaderField& field = fields[row];
        auto* byte = new QTableWidgetItem(QString::number(field.byte));
        byte->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        table->setItem(row, 0, byte);
        table->setItem(row, 1, new QTableWidgetItem(field.name));
        auto* value = new QTableWidgetItem(valueText(read(field)));
        value->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        table->setItem(row, 2, value);
        table->setItem(row, 3, new QTableWidgetItem(field.description));
    }
    table->resizeColumnsToContents();
}

}  // namespace

HeadersPanel::HeadersPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    title_ = new QLabel(tr("No SEG-Y file"), this);
    title_->setWordWrap(true);
    layout->addWidget(title_);
    auto* tabs = new QTabWidget(this);
    layout->addWidget(tabs);

    text_ = new QPlainTextEdit(this);
    text_->setObjectName("textHeader");
    text_->setReadOnly(true);
    text_->setLineWrapMode(QPlainTextEdit::NoWrap);
    text_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    tabs->addTab(text_, tr("Text"));

    binary_ = makeFieldTable(this);
    binary_->setObjectName("binaryHeader");
    tabs->addTab(binary_, tr("Binary"));

    auto* tracePage = new QWidget(this);
    auto* traceLayout = new QVBoxLayout(tracePage);
    auto* stepper = new QHBoxLayout;
    auto* previous = new QToolButton(tracePage);
    previous->setArrowType(Qt::LeftArrow);
    previous->setToolTip(tr("Previous trace"));
    traceSpin_ = new QSpinBox(tracePage);
    traceSpin_->setObjectName("traceSpin");
    traceSpin_->setPrefix(tr("trace "));
    auto* next = new QToolButton(tracePage);
    next->setArrowType(Qt::RightArrow);
    next->setToolTip(tr("Next trace"));
    stepper->addWidget(previous);
    stepper->addWidget(traceSpin_, 1);
    stepper->addWidget(next);
    traceLayout->addLayout(stepper);
    trace_ = makeFieldTable(tracePage);
    trace_->setObjectName("traceHeader");
    traceLayout->addWidget(trace_);
    tabs->addTab(tracePage, tr("Trace"));

    connect(previous, &QToolButton::clicked, traceSpin_, &QSpinBox::stepDown);
    connect(next, &QToolButton::clicked, traceSpin_, &QSpinBox::stepUp);
    connect(traceSpin_, qOverload<int>(&QSpinBox::valueChanged), this,
            [this](int trace) { showTrace(trace); });
    setFile(nullptr);
}

void HeadersPanel::setFile(std::shared_ptr<const segy::SegyFile> file) {
    file_ = std::move(file);
    if (file_ == nullptr) {
        title_->setText(tr("No SEG-Y file"));
        text_->clear();
        binary_->setRowCount(0);
        trace_->setRowCount(0);
        traceSpin_->setRange(0, 0);
        return;
    }
    title_->setText(QString::fromStdString(file_->path()));
    QStringList lines;
    for (const std::string& line : segy::textHeaderLines(file_->textHeader())) {
        lines << QString::fromLatin1(line.c_str(), static_cast<int>(line.size()));
    }
    text_->setPlainText(lines.join('\n'));
    fillFields(binary_, segy::binaryHeaderFields(),
               [this](const segy::HeaderField& field) { return file_->binaryField(field); });
    const QSignalBlocker blocker(traceSpin_);
    traceSpin_->setRange(0, static_cast<int>(std::max<std::int64_t>(file_->traceCount() - 1, 0)));
    traceSpin_->setSuffix(tr(" of %1").arg(file_->traceCount()));
    traceSpin_->setValue(0);
    showTrace(0);
}

void HeadersPanel::showTrace(std::int64_t trace) {
    if (file_ == nullptr || trace < 0 || trace >= file_->traceCount()) {
        trace_->setRowCount(0);
        return;
    }
    if (traceSpin_->value() != trace) {
        const QSignalBlocker blocker(traceSpin_);
        traceSpin_->setValue(static_cast<int>(trace));
    }
    fillFields(trace_, segy::traceHeaderFields(), [this, trace](const segy::HeaderField& field) {
        return file_->traceField(trace, field);
    });
}

}  // namespace seisview::app
