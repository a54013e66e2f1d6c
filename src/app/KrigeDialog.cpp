#include "seisview/app/KrigeDialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent>
#include <algorithm>
#include <cmath>
#include <exception>

#include "seisview/app/ErrorMessage.h"
#include "seisview/app/JobProgress.h"
#include "seisview/app/VariogramPlot.h"
#include "seisview/borehole/Tops.h"
#include "seisview/wells/WellStore.h"

namespace seisview::app {
namespace {

// The grid `seis krige --grid` is usually given for a first look: coarse enough to take seconds.
constexpr std::array<std::int64_t, 3> kDefaultGrid = {40, 40, 20};
constexpr int kDefaultNeighbours = 24;  // seis krige's --neighbours

const borehole::Method kMethods[] = {borehole::Method::Indicator, borehole::Method::Ordinary,
                                     borehole::Method::Simple, borehole::Method::Idw};
const borehole::ModelType kModels[] = {
    borehole::ModelType::Spherical, borehole::ModelType::Exponential, borehole::ModelType::Gaussian,
    borehole::ModelType::Linear, borehole::ModelType::Power};

QString methodTitle(borehole::Method method) {
    switch (method) {
        case borehole::Method::Indicator:
            return QObject::tr("Indicator kriging (formations)");
        case borehole::Method::Ordinary:
            return QObject::tr("Ordinary kriging");
        case borehole::Method::Simple:
            return QObject::tr("Simple kriging");
        case borehole::Method::Idw:
            break;
    }
    return QObject::tr("Inverse distance weighting");
}

QJsonArray structuresJson(const borehole::Variogram& v) {
    QJsonArray list;
    for (const auto& s : v.structures()) {
        QJsonObject j{{"model", borehole::modelShortName(s.type)}, {"psill", s.partialSill}};
        if (s.type != borehole::ModelType::Nugget) {
            j["range"] = s.range;
        }
        list.append(j);
    }
    return list;
}

QDoubleSpinBox* numberSpin(QWidget* parent, double low, double high, int decimals,
                           const QString& name) {
    auto* spin = new QDoubleSpinBox(parent);
    spin->setObjectName(name);
    spin->setRange(low, high);
    spin->setDecimals(decimals);
    spin->setKeyboardTracking(false);  // one change per number typed, not per digit
    spin->setAccelerated(true);
    return spin;
}

bool sameModel(const borehole::Variogram& a, const borehole::Variogram& b) {
    return a.describe() == b.describe();
}

}  // namespace

KrigeJob::KrigeJob(QObject* parent) : QObject(parent) {
    connect(&watcher_, &QFutureWatcher<KrigeOutcome>::finished, this,
            [this] { emit finished(watcher_.result()); });
}

KrigeJob::~KrigeJob() {
    // The worker calls back into this object: stop it before the object goes.
    cancelRequested_ = true;
    watcher_.waitForFinished();
}

void KrigeJob::start(borehole::SampleSet samples, const QString& target,
                     const borehole::KrigeOptions& options) {
    cancelRequested_ = false;
    auto set = std::make_shared<const borehole::SampleSet>(std::move(samples));
    const std::string targetPath = target.toStdString();
    watcher_.setFuture(QtConcurrent::run([this, set, targetPath, options] {
        KrigeOutcome outcome;
        const auto report = relayProgress(this, &KrigeJob::progress, cancelRequested_);
        try {
            outcome.result = borehole::krigeToWorkArea(*set, targetPath, options, report);
        } catch (const borehole::KrigingCancelled&) {
            outcome.cancelled = true;
        } catch (const std::exception& e) {
            outcome.error = messageOf(e);
        }
        return outcome;
    }));
}

struct KrigeDialog::Private {
    KrigeJob job;
    borehole::SampleSet samples;
    bool samplesRead = false;
    std::vector<borehole::VariogramBin> bins;
    std::optional<bool> binsOfIndicators;       // whether the bins are of indicators or of values
    std::optional<borehole::Variogram> fitted;  // the fit's model while the fields still hold it
    QJsonObject fitJson;
    QString folder = QDir::homePath();
    bool targetEdited = false;
    QTimer reloadTimer;

    QLabel* wellsLabel = nullptr;
    QRadioButton* topsRadio = nullptr;
    QRadioButton* propertyRadio = nullptr;
    QDoubleSpinBox* spacing = nullptr;
    QComboBox* property = nullptr;
    QLabel* samplesLabel = nullptr;
    QComboBox* method = nullptr;
    QDoubleSpinBox* mean = nullptr;
    QDoubleSpinBox* power = nullptr;
    QLabel* meanLabel = nullptr;
    QLabel* powerLabel = nullptr;
    QSpinBox* neighbours = nullptr;
    QGroupBox* variogramBox = nullptr;
    QComboBox* model = nullptr;
    QDoubleSpinBox* nugget = nullptr;
    QDoubleSpinBox* sill = nullptr;
    QDoubleSpinBox* range = nullptr;
    QDoubleSpinBox* ratio = nullptr;
    QPushButton* fit = nullptr;
    VariogramPlot* plot = nullptr;
    std::array<QSpinBox*, 3> counts{};
    std::array<QDoubleSpinBox*, 3> first{};
    std::array<QDoubleSpinBox*, 3> last{};
    QLabel* nodesLabel = nullptr;
    QLineEdit* target = nullptr;
    QCheckBox* overwrite = nullptr;
    QLabel* status = nullptr;
    QProgressBar* progress = nullptr;
    QPushButton* cancel = nullptr;
    QPushButton* run = nullptr;
};

KrigeDialog::KrigeDialog(std::shared_ptr<wells::WellStore> store, const QStringList& wells,
                         QWidget* parent)
    : QDialog(parent), store_(std::move(store)), wells_(wells), d_(std::make_unique<Private>()) {
    setObjectName("krigeDialog");
    setWindowTitle(tr("Krige wells"));
    buildUi();
    d_->reloadTimer.setSingleShot(true);
    d_->reloadTimer.setInterval(400);  // typing a spacing reads the store once, at the end
    connect(&d_->reloadTimer, &QTimer::timeout, this, [this] { reloadSamples(); });
    connect(&d_->job, &KrigeJob::progress, this, [this](double fraction, double seconds) {
        d_->progress->setValue(static_cast<int>(fraction * 1000.0));
        d_->progress->setFormat(tr("%p% (%1 s)").arg(seconds, 0, 'f', 1));
    });
    connect(&d_->job, &KrigeJob::finished, this, &KrigeDialog::onFinished);
    setInput(Input::FormationTops);
}

KrigeDialog::~KrigeDialog() = default;

void KrigeDialog::buildUi() {
    Private& d = *d_;
    auto* columns = new QHBoxLayout;
    auto* left = new QVBoxLayout;
    auto* right = new QVBoxLayout;
    columns->addLayout(left, 0);
    columns->addLayout(right, 1);

    d.wellsLabel = new QLabel(this);
    d.wellsLabel->setObjectName("krigeWellsLabel");
    d.wellsLabel->setWordWrap(true);
    const QString names =
        wells_.size() > 8 ? wells_.mid(0, 8).join(", ") + ", …" : wells_.join(", ");
    d.wellsLabel->setText(wells_.size() == 1 ? tr("1 well: %1").arg(names)
                                             : tr("%1 wells: %2").arg(wells_.size()).arg(names));
    d.wellsLabel->setToolTip(wells_.join(", "));
    left->addWidget(d.wellsLabel);

    auto* samplesBox = new QGroupBox(tr("What to krige"), this);
    auto* samplesGrid = new QGridLayout(samplesBox);
    d.topsRadio = new QRadioButton(tr("Formation tops, a sample every"), samplesBox);
    d.topsRadio->setObjectName("krigeTopsRadio");
    d.spacing = numberSpin(samplesBox, 0.01, 1e5, 2, "krigeSpacing");
    d.spacing->setValue(10.0);  // seis krige's --spacing
    d.spacing->setToolTip(tr("Down each hole, the first half a spacing below each top"));
    d.propertyRadio = new QRadioButton(tr("A property of the values"), samplesBox);
    d.propertyRadio->setObjectName("krigePropertyRadio");
    d.property = new QComboBox(samplesBox);
    d.property->setObjectName("krigeProperty");
    try {
        for (const std::string& name : store_->properties()) {
            d.property->addItem(QString::fromStdString(name));
        }
    } catch (const std::exception& e) {
        d.property->setToolTip(messageOf(e));
    }
    d.propertyRadio->setEnabled(d.property->count() > 0);
    d.property->setEnabled(false);
    d.topsRadio->setChecked(true);
    d.samplesLabel = new QLabel(samplesBox);
    d.samplesLabel->setObjectName("krigeSamplesLabel");
    d.samplesLabel->setWordWrap(true);
    samplesGrid->addWidget(d.topsRadio, 0, 0);
    samplesGrid->addWidget(d.spacing, 0, 1);
    samplesGrid->addWidget(d.propertyRadio, 1, 0);
    samplesGrid->addWidget(d.property, 1, 1);
    samplesGrid->addWidget(d.samplesLabel, 2, 0, 1, 2);
    left->addWidget(samplesBox);

    auto* estimatorBox = new QGroupBox(tr("Estimator"), this);
    auto* estimatorForm = new QFormLayout(estimatorBox);
    d.method = new QComboBox(estimatorBox);
    d.method->setObjectName("krigeMethod");
    for (const borehole::Method m : kMethods) {
        d.method->addItem(methodTitle(m), static_cast<int>(m));
    }
    estimatorForm->addRow(tr("Method"), d.method);
    d.mean = numberSpin(estimatorBox, -1e12, 1e12, 4, "krigeMean");
    d.mean->setToolTip(tr("Simple kriging's known mean (default: the samples' mean)"));
    d.meanLabel = new QLabel(tr("Mean"), estimatorBox);
    estimatorForm->addRow(d.meanLabel, d.mean);
    d.power = numberSpin(estimatorBox, 0.1, 20.0, 2, "krigePower");
    d.power->setValue(2.0);  // seis krige's --power
    d.powerLabel = new QLabel(tr("Power"), estimatorBox);
    estimatorForm->addRow(d.powerLabel, d.power);
    d.neighbours = new QSpinBox(estimatorBox);
    d.neighbours->setObjectName("krigeNeighbours");
    d.neighbours->setRange(0, 100000);
    d.neighbours->setValue(kDefaultNeighbours);
    d.neighbours->setSpecialValueText(tr("every sample"));
    d.neighbours->setToolTip(tr("The K nearest samples by plain distance, as gstat's nmax"));
    estimatorForm->addRow(tr("Neighbours"), d.neighbours);
    left->addWidget(estimatorBox);

    auto* gridBox = new QGroupBox(tr("Grid"), this);
    auto* grid = new QGridLayout(gridBox);
    grid->addWidget(new QLabel(tr("Nodes"), gridBox), 0, 1);
    grid->addWidget(new QLabel(tr("First"), gridBox), 0, 2);
    grid->addWidget(new QLabel(tr("Last"), gridBox), 0, 3);
    for (int axis = 0; axis < 3; ++axis) {
        const QString name = QString(QChar("xyz"[axis]));
        grid->addWidget(new QLabel(name, gridBox), axis + 1, 0);
        d.counts[axis] = new QSpinBox(gridBox);
        d.counts[axis]->setObjectName("krigeCount" + name);
        d.counts[axis]->setRange(1, 4000);
        d.counts[axis]->setValue(static_cast<int>(kDefaultGrid[axis]));
        d.counts[axis]->setKeyboardTracking(false);
        d.first[axis] = numberSpin(gridBox, -1e9, 1e9, 1, "krigeFirst" + name);
        d.last[axis] = numberSpin(gridBox, -1e9, 1e9, 1, "krigeLast" + name);
        grid->addWidget(d.counts[axis], axis + 1, 1);
        grid->addWidget(d.first[axis], axis + 1, 2);
        grid->addWidget(d.last[axis], axis + 1, 3);
        connect(d.counts[axis], qOverload<int>(&QSpinBox::valueChanged), this,
                [this] { updateNodeCount(); });
    }
    d.nodesLabel = new QLabel(gridBox);
    d.nodesLabel->setObjectName("krigeNodesLabel");
    auto* extent = new QPushButton(tr("Samples' extent"), gridBox);
    extent->setObjectName("krigeExtentButton");
    extent->setToolTip(tr("The first and last nodes on the samples' bounding box"));
    grid->addWidget(d.nodesLabel, 4, 0, 1, 3);
    grid->addWidget(extent, 4, 3);
    left->addWidget(gridBox);

    auto* outputRow = new QHBoxLayout;
    outputRow->addWidget(new QLabel(tr("Work area"), this));
    d.target = new QLineEdit(this);
    d.target->setObjectName("krigeTarget");
    auto* browse = new QPushButton(tr("…"), this);
    browse->setToolTip(tr("Choose the folder of the new work area"));
    outputRow->addWidget(d.target, 1);
    outputRow->addWidget(browse);
    left->addLayout(outputRow);
    d.overwrite = new QCheckBox(tr("Replace an existing work area"), this);
    d.overwrite->setObjectName("krigeOverwrite");
    left->addWidget(d.overwrite);
    left->addStretch(1);

    d.variogramBox = new QGroupBox(tr("Variogram"), this);
    auto* variogram = new QVBoxLayout(d.variogramBox);
    auto* fields = new QGridLayout;
    d.model = new QComboBox(d.variogramBox);
    d.model->setObjectName("krigeModel");
    for (const borehole::ModelType type : kModels) {
        d.model->addItem(QString(borehole::modelShortName(type)), static_cast<int>(type));
    }
    d.model->setItemText(0, tr("spherical"));
    d.model->setItemText(1, tr("exponential"));
    d.model->setItemText(2, tr("Gaussian"));
    d.model->setItemText(3, tr("linear"));
    d.model->setItemText(4, tr("power"));
    d.nugget = numberSpin(d.variogramBox, 0.0, 1e12, 5, "krigeNugget");
    d.sill = numberSpin(d.variogramBox, 0.0, 1e12, 5, "krigeSill");
    d.sill->setToolTip(tr("The structure's partial sill (the total sill less the nugget)"));
    d.range = numberSpin(d.variogramBox, 1e-6, 1e9, 3, "krigeRange");
    d.range->setToolTip(
        tr("gstat's range: spherical reaches its sill there; exponential is 1-exp(-h/R); "
           "Gaussian 1-exp(-(h/R)^2); power: the exponent (0 to 2)"));
    d.ratio = numberSpin(d.variogramBox, 0.0001, 1.0, 4, "krigeVerticalRatio");
    d.ratio->setValue(1.0);
    d.ratio->setToolTip(
        tr("The vertical range as a share of the horizontal one (gstat's anisotropy ratio)"));
    d.fit = new QPushButton(tr("Fit"), d.variogramBox);
    d.fit->setObjectName("krigeFitButton");
    d.fit->setToolTip(
        tr("Fit nugget, sill and range to the experimental variogram by weighted least squares "
           "(gstat's fit.variogram), starting from the fields"));
    fields->addWidget(new QLabel(tr("Model"), d.variogramBox), 0, 0);
    fields->addWidget(d.model, 0, 1);
    fields->addWidget(new QLabel(tr("Nugget"), d.variogramBox), 0, 2);
    fields->addWidget(d.nugget, 0, 3);
    fields->addWidget(new QLabel(tr("Partial sill"), d.variogramBox), 1, 0);
    fields->addWidget(d.sill, 1, 1);
    fields->addWidget(new QLabel(tr("Range"), d.variogramBox), 1, 2);
    fields->addWidget(d.range, 1, 3);
    fields->addWidget(new QLabel(tr("Vertical ratio"), d.variogramBox), 2, 0);
    fields->addWidget(d.ratio, 2, 1);
    fields->addWidget(d.fit, 2, 3);
    variogram->addLayout(fields);
    d.plot = new VariogramPlot(d.variogramBox);
    d.plot->setMinimumSize(360, 240);
    variogram->addWidget(d.plot, 1);
    right->addWidget(d.variogramBox, 1);

    d.status = new QLabel(this);
    d.status->setObjectName("krigeStatus");
    d.status->setWordWrap(true);
    d.status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* progressRow = new QHBoxLayout;
    d.progress = new QProgressBar(this);
    d.progress->setObjectName("krigeProgress");
    d.progress->setRange(0, 1000);
    d.progress->setValue(0);
    d.cancel = new QPushButton(tr("Cancel"), this);
    d.cancel->setObjectName("krigeCancelButton");
    d.cancel->setToolTip(tr("Stop the kriging; nothing is written"));
    d.cancel->setEnabled(false);
    progressRow->addWidget(d.progress, 1);
    progressRow->addWidget(d.cancel);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    d.run = buttons->addButton(tr("Krige"), QDialogButtonBox::ActionRole);
    d.run->setObjectName("krigeRunButton");
    d.run->setDefault(true);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(columns, 1);
    layout->addWidget(d.status);
    layout->addLayout(progressRow);
    layout->addWidget(buttons);

    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    // The Krige button runs and leaves the dialog open; a success closes it (accept()).
    connect(d.run, &QPushButton::clicked, this, &KrigeDialog::run);
    connect(d.cancel, &QPushButton::clicked, this, &KrigeDialog::cancel);
    connect(d.topsRadio, &QRadioButton::toggled, this, [this](bool tops) {
        d_->property->setEnabled(!tops);
        setInput(tops ? Input::FormationTops : Input::Property, d_->property->currentText());
    });
    connect(d.property, qOverload<int>(&QComboBox::activated), this, [this] {
        if (d_->propertyRadio->isChecked()) {
            setInput(Input::Property, d_->property->currentText());
        }
    });
    connect(d.spacing, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
        if (d_->topsRadio->isChecked()) {
            d_->reloadTimer.start();
        }
    });
    connect(d.method, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
        updateMethodFields();
        // Indicators or the values themselves: another quantity, other bins and defaults.
        const bool indicators =
            method() == borehole::Method::Indicator && d_->samples.categorical();
        if (d_->binsOfIndicators != indicators) {
            updateExperimental(true);
        }
        updatePlot();
    });
    for (QDoubleSpinBox* spin : {d.nugget, d.sill, d.range}) {
        connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this] { updatePlot(); });
    }
    connect(d.model, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this] { updatePlot(); });
    connect(d.ratio, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
        updateExperimental(false);  // lags are measured after the anisotropy's scaling
        updatePlot();
    });
    connect(d.fit, &QPushButton::clicked, this, [this] { fit(); });
    connect(extent, &QPushButton::clicked, this, &KrigeDialog::boundsFromSamples);
    connect(d.target, &QLineEdit::textEdited, this, [this] { d_->targetEdited = true; });
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString folder = QFileDialog::getSaveFileName(
            this, tr("New work area"), target(), QString(), nullptr,
            QFileDialog::ShowDirsOnly | QFileDialog::DontConfirmOverwrite);
        if (!folder.isEmpty()) {
            setTarget(folder);
        }
    });
    updateMethodFields();
}

void KrigeDialog::setWorkAreaFolder(const QString& folder) {
    d_->folder = folder;
    proposeTarget();
}

void KrigeDialog::proposeTarget() {
    if (d_->targetEdited) {
        return;
    }
    const std::string location = store_ != nullptr ? store_->location() : std::string();
    const QString stem = wells::isPostgresLocation(location)
                             ? QString("wells")
                             : QFileInfo(QString::fromStdString(location)).completeBaseName();
    const QString what = input() == Input::FormationTops ? QString("formations") : property();
    d_->target->setText(QDir(d_->folder).filePath(stem + "-" + what));
}

void KrigeDialog::setInput(Input input, const QString& property) {
    {
        const QSignalBlocker blockTops(d_->topsRadio);
        const QSignalBlocker blockProperty(d_->propertyRadio);
        (input == Input::FormationTops ? d_->topsRadio : d_->propertyRadio)->setChecked(true);
        d_->property->setEnabled(input == Input::Property);
    }
    if (input == Input::Property && !property.isEmpty()) {
        d_->property->setCurrentText(property);
    }
    proposeTarget();
    if (reloadSamples()) {
        // Formations are kriged by their indicators; numbers by ordinary kriging.
        setMethod(d_->samples.categorical() ? borehole::Method::Indicator
                                            : borehole::Method::Ordinary);
    }
}

KrigeDialog::Input KrigeDialog::input() const {
    return d_->topsRadio->isChecked() ? Input::FormationTops : Input::Property;
}

QString KrigeDialog::property() const {
    return d_->property->currentText();
}

void KrigeDialog::setSpacing(double spacing) {
    d_->spacing->setValue(spacing);
    if (input() == Input::FormationTops) {
        d_->reloadTimer.stop();
        reloadSamples();
    }
}

double KrigeDialog::spacing() const {
    return d_->spacing->value();
}

bool KrigeDialog::reloadSamples() {
    d_->reloadTimer.stop();
    borehole::ReadOptions read;
    read.spacing = d_->spacing->value();
    std::vector<std::string> names;
    for (const QString& name : wells_) {
        names.push_back(name.toStdString());
    }
    borehole::SampleSet set;
    try {
        if (names.empty()) {
            throw std::invalid_argument("no wells are checked Krige in the wells panel");
        }
        if (input() == Input::FormationTops) {
            set = borehole::sampleTops(store_->topsTable(names), read);
        } else {
            set = store_->samples(property().toStdString(), names, read);
        }
        if (set.samples.size() < 2) {
            throw std::invalid_argument(set.path + ": the wells checked hold " +
                                        std::to_string(set.samples.size()) +
                                        " samples; kriging needs at least 2");
        }
    } catch (const std::exception& e) {
        d_->samples = borehole::SampleSet();
        d_->samplesRead = false;
        d_->bins.clear();
        d_->plot->setExperimental({});
        d_->samplesLabel->setText(tr("No samples"));
        d_->status->setText(messageOf(e));
        d_->run->setEnabled(false);
        showError(this, tr("Krige"), messageOf(e));
        return false;
    }
    d_->samples = std::move(set);
    d_->samplesRead = true;
    const borehole::SampleSet& s = d_->samples;
    QString text = tr("%1 samples from %2 wells").arg(s.samples.size()).arg(wells_.size());
    if (s.categorical()) {
        text += s.formations.size() == 1 ? tr(", 1 formation")
                                         : tr(", %1 formations").arg(s.formations.size());
    }
    if (s.mergedSamples > 0) {
        text += tr(", %1 coincident merged").arg(s.mergedSamples);
    }
    d_->samplesLabel->setText(text);
    d_->samplesLabel->setToolTip(QString::fromStdString([&] {
                                     std::string notes;
                                     for (const std::string& note : s.notes) {
                                         notes += note + "\n";
                                     }
                                     return notes;
                                 }())
                                     .trimmed());
    d_->status->clear();
    d_->run->setEnabled(!running());
    boundsFromSamples();
    d_->mean->setValue(borehole::modellingDefaults(s, borehole::Method::Ordinary, {}).mean);
    updateExperimental(true);
    updatePlot();
    return true;
}

const borehole::SampleSet& KrigeDialog::samples() const {
    return d_->samples;
}

void KrigeDialog::setMethod(borehole::Method method) {
    d_->method->setCurrentIndex(d_->method->findData(static_cast<int>(method)));
}

borehole::Method KrigeDialog::method() const {
    return static_cast<borehole::Method>(d_->method->currentData().toInt());
}

void KrigeDialog::updateMethodFields() {
    const borehole::Method m = method();
    d_->mean->setVisible(m == borehole::Method::Simple);
    d_->meanLabel->setVisible(m == borehole::Method::Simple);
    d_->power->setVisible(m == borehole::Method::Idw);
    d_->powerLabel->setVisible(m == borehole::Method::Idw);
    d_->variogramBox->setEnabled(m != borehole::Method::Idw);
}

std::vector<borehole::Sample> KrigeDialog::modelledSamples() const {
    return borehole::modellingDefaults(d_->samples, method(), anisotropy()).modelled;
}

borehole::Anisotropy KrigeDialog::anisotropy() const {
    borehole::Anisotropy a;
    a.ratioVertical = d_->ratio->value();
    return a;
}

void KrigeDialog::updateExperimental(bool defaults) {
    if (!d_->samplesRead) {
        return;
    }
    const bool indicators = method() == borehole::Method::Indicator && d_->samples.categorical();
    const std::vector<borehole::Sample> modelled = modelledSamples();
    try {
        borehole::ExperimentalOptions options;
        options.anisotropy = anisotropy();
        d_->bins = borehole::experimentalVariogram(modelled, options);
    } catch (const std::exception& e) {
        d_->bins.clear();
        d_->status->setText(messageOf(e));
    }
    d_->plot->setExperimental(d_->bins);
    d_->binsOfIndicators = indicators;
    if (!defaults) {
        return;
    }
    // seis krige's defaults: the modelled values' variance as the sill, no nugget, and a range
    // of a third of the cutoff (a ninth of the samples' diagonal).
    const borehole::ModellingDefaults start =
        borehole::modellingDefaults(d_->samples, method(), anisotropy());
    const double variance = start.variance;
    const double diagonal = start.diagonal;
    setVariogram(static_cast<borehole::ModelType>(d_->model->currentData().toInt()), 0.0,
                 variance > 0.0 ? variance : 1.0, diagonal > 0.0 ? diagonal / 9.0 : 1.0);
}

borehole::Variogram KrigeDialog::variogram() const {
    std::vector<borehole::Structure> structures;
    if (d_->nugget->value() > 0.0) {
        structures.push_back({borehole::ModelType::Nugget, d_->nugget->value(), 0.0, {}});
    }
    structures.push_back({static_cast<borehole::ModelType>(d_->model->currentData().toInt()),
                          d_->sill->value(), d_->range->value(), anisotropy()});
    return borehole::Variogram(std::move(structures));
}

void KrigeDialog::setVariogram(borehole::ModelType type, double nugget, double partialSill,
                               double range) {
    {
        // One redraw for the four fields.
        const QSignalBlocker b1(d_->model), b2(d_->nugget), b3(d_->sill), b4(d_->range);
        d_->model->setCurrentIndex(d_->model->findData(static_cast<int>(type)));
        // Decimals follow the size of the numbers (an indicator's sill is a fraction, a depth's
        // variance thousands).
        const double scale = std::max({nugget, partialSill, 1e-12});
        const int decimals = std::clamp(4 - static_cast<int>(std::floor(std::log10(scale))), 1, 8);
        d_->nugget->setDecimals(decimals);
        d_->sill->setDecimals(decimals);
        d_->nugget->setSingleStep(std::pow(10.0, -decimals + 1));
        d_->sill->setSingleStep(std::pow(10.0, -decimals + 1));
        d_->nugget->setValue(nugget);
        d_->sill->setValue(partialSill);
        const int rangeDecimals =
            std::clamp(3 - static_cast<int>(std::floor(std::log10(std::max(range, 1e-12)))), 0, 6);
        d_->range->setDecimals(rangeDecimals);
        d_->range->setSingleStep(std::max(range / 20.0, std::pow(10.0, -rangeDecimals)));
        d_->range->setValue(range);
    }
    updatePlot();
}

void KrigeDialog::updatePlot() {
    if (method() == borehole::Method::Idw) {
        d_->plot->setModel(std::nullopt);
        return;
    }
    try {
        const borehole::Variogram model = variogram();
        d_->plot->setModel(model);
        if (d_->fitted && !sameModel(*d_->fitted, model)) {
            d_->fitted.reset();  // the fields were changed after the fit: it no longer applies
        }
    } catch (const std::exception& e) {
        d_->plot->setModel(std::nullopt);
        d_->status->setText(messageOf(e));
    }
}

bool KrigeDialog::fit() {
    if (d_->bins.empty()) {
        d_->status->setText(tr("No experimental variogram to fit"));
        return false;
    }
    const borehole::Variogram current = variogram();
    // As seis krige --fit: a nugget is always fitted, starting from a tenth of the sill when the
    // field holds none.
    const double total = d_->nugget->value() + d_->sill->value();
    std::vector<borehole::Structure> initial;
    initial.push_back({borehole::ModelType::Nugget,
                       d_->nugget->value() > 0.0 ? d_->nugget->value() : 0.1 * total,
                       0.0,
                       {}});
    initial.push_back({static_cast<borehole::ModelType>(d_->model->currentData().toInt()),
                       total - initial.front().partialSill, d_->range->value(), anisotropy()});
    const borehole::Variogram start(initial);
    borehole::FitResult result;
    try {
        result = borehole::fitVariogram(d_->bins, start);
    } catch (const std::exception& e) {
        d_->status->setText(messageOf(e));
        showError(this, tr("Fit variogram"), messageOf(e));
        return false;
    }
    double nugget = 0.0;
    const borehole::Structure* main = nullptr;
    for (const borehole::Structure& s : result.model.structures()) {
        if (s.type == borehole::ModelType::Nugget) {
            nugget += s.partialSill;
        } else {
            main = &s;
        }
    }
    if (main == nullptr) {
        d_->status->setText(tr("The fit gave no structure"));
        return false;
    }
    setVariogram(main->type, nugget, main->partialSill, main->range);
    d_->fitted = variogram();
    QJsonArray table;
    for (const borehole::VariogramBin& b : d_->bins) {
        table.append(QJsonObject{{"distance", b.distance},
                                 {"semivariance", b.semivariance},
                                 {"pairs", static_cast<double>(b.pairs)}});
    }
    d_->fitJson = QJsonObject{{"initial", structuresJson(start)},
                              {"weights", "pairs / distance^2 (gstat fit.method 7)"},
                              {"weighted_squares", result.weightedSquares},
                              {"converged", result.converged}};
    d_->status->setText(
        result.converged
            ? tr("Fitted: weighted squares %1").arg(result.weightedSquares, 0, 'g', 4)
            : tr("Fitted, but the search did not converge (the data may show no range): "
                 "weighted squares %1")
                  .arg(result.weightedSquares, 0, 'g', 4));
    return true;
}

const std::vector<borehole::VariogramBin>& KrigeDialog::experimental() const {
    return d_->bins;
}

void KrigeDialog::setNeighbours(int neighbours) {
    d_->neighbours->setValue(neighbours);
}

void KrigeDialog::setGridCounts(const std::array<std::int64_t, 3>& counts) {
    for (int axis = 0; axis < 3; ++axis) {
        d_->counts[axis]->setValue(static_cast<int>(counts[axis]));
    }
}

void KrigeDialog::setBounds(const std::array<double, 3>& first, const std::array<double, 3>& last) {
    for (int axis = 0; axis < 3; ++axis) {
        d_->first[axis]->setValue(first[axis]);
        d_->last[axis]->setValue(last[axis]);
    }
    updateNodeCount();
}

void KrigeDialog::boundsFromSamples() {
    std::array<double, 3> low{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    std::array<double, 3> high{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const borehole::Sample& s : d_->samples.samples) {
        const double p[3] = {s.x, s.y, s.z};
        for (int i = 0; i < 3; ++i) {
            low[i] = std::min(low[i], p[i]);
            high[i] = std::max(high[i], p[i]);
        }
    }
    if (d_->samples.samples.empty()) {
        return;
    }
    setBounds(low, high);
}

borehole::GridSpec KrigeDialog::grid() const {
    borehole::GridSpec g;
    for (int axis = 0; axis < 3; ++axis) {
        g.count[axis] = d_->counts[axis]->value();
        g.first[axis] = d_->first[axis]->value();
        g.last[axis] = d_->last[axis]->value();
    }
    return g;
}

void KrigeDialog::updateNodeCount() {
    const borehole::GridSpec g = grid();
    d_->nodesLabel->setText(tr("%1 nodes, steps %2, %3, %4")
                                .arg(g.nodes())
                                .arg(g.step(0), 0, 'g', 4)
                                .arg(g.step(1), 0, 'g', 4)
                                .arg(g.step(2), 0, 'g', 4));
}

QString KrigeDialog::target() const {
    return d_->target->text();
}

void KrigeDialog::setTarget(const QString& folder) {
    d_->target->setText(folder);
    d_->targetEdited = true;
}

void KrigeDialog::setOverwrite(bool overwrite) {
    d_->overwrite->setChecked(overwrite);
}

void KrigeDialog::run() {
    if (running()) {
        return;
    }
    if (d_->reloadTimer.isActive() && !reloadSamples()) {
        return;  // a spacing typed a moment ago: krige what it gives
    }
    if (!d_->samplesRead) {
        showError(this, tr("Krige"), tr("There are no samples to krige."));
        return;
    }
    const borehole::Method m = method();
    if (m == borehole::Method::Indicator && !d_->samples.categorical()) {
        showError(this, tr("Krige"),
                  tr("Indicator kriging needs formations: krige formation tops, or choose "
                     "another method for %1.")
                      .arg(property()));
        return;
    }
    if (target().trimmed().isEmpty()) {
        showError(this, tr("Krige"), tr("Give the folder of the work area to write."));
        return;
    }
    borehole::KrigeOptions options;
    borehole::GriddingOptions& g = options.gridding;
    g.estimator.method = m;
    g.estimator.power = d_->power->value();
    g.estimator.mean = d_->mean->value();
    g.estimator.search.neighbours = static_cast<std::size_t>(d_->neighbours->value());
    g.grid = grid();
    try {
        g.grid.validate();
        if (m != borehole::Method::Idw) {
            g.estimator.variogram = variogram();
        }
    } catch (const std::exception& e) {
        showError(this, tr("Krige"), messageOf(e));
        return;
    }
    options.overwrite = d_->overwrite->isChecked();
    QJsonObject extra{{"command", "seisview"},
                      {"store", QString::fromStdString(store_->location())},
                      {"wells", QJsonArray::fromStringList(wells_)}};
    extra["input"] = input() == Input::FormationTops
                         ? QJsonObject{{"formation_tops", true}, {"spacing", spacing()}}
                         : QJsonObject{{"property", property()}};
    if (m != borehole::Method::Idw && d_->fitted && sameModel(*d_->fitted, variogram())) {
        QJsonArray table;
        for (const borehole::VariogramBin& b : d_->bins) {
            table.append(QJsonObject{{"distance", b.distance},
                                     {"semivariance", b.semivariance},
                                     {"pairs", static_cast<double>(b.pairs)}});
        }
        extra["experimental_variogram"] = table;
        extra["fit"] = d_->fitJson;
    }
    options.extraJson = QJsonDocument(extra).toJson(QJsonDocument::Compact).toStdString();

    d_->progress->setValue(0);
    d_->progress->setFormat(tr("%p%"));
    d_->cancel->setEnabled(true);
    d_->run->setEnabled(false);
    d_->status->setText(tr("Kriging into %1…").arg(target()));
    d_->job.start(d_->samples, target(), options);
}

void KrigeDialog::cancel() {
    d_->job.cancel();
}

bool KrigeDialog::running() const {
    return d_->job.running();
}

void KrigeDialog::onFinished(const KrigeOutcome& outcome) {
    d_->cancel->setEnabled(false);
    d_->run->setEnabled(d_->samplesRead);
    if (outcome.result) {
        d_->progress->setValue(1000);
        QString text = tr("Made %1 in %2 s.")
                           .arg(QString::fromStdString(outcome.result->path))
                           .arg(outcome.result->stats.seconds, 0, 'f', 1);
        for (const std::string& warning : outcome.result->warnings) {
            text += "\n" + QString::fromStdString(warning);
        }
        d_->status->setText(text);
        emit krigingEnded(true, false);
        emit workAreaCreated(QString::fromStdString(outcome.result->path));
        accept();
        return;
    }
    d_->progress->setValue(0);
    if (outcome.cancelled) {
        d_->status->setText(tr("Cancelled: no work area was written."));
    } else {
        d_->status->setText(outcome.error);
        showError(this, tr("Krige"), outcome.error);
    }
    emit krigingEnded(false, outcome.cancelled);
}

QString KrigeDialog::statusText() const {
    return d_->status->text();
}

VariogramPlot* KrigeDialog::plot() const {
    return d_->plot;
}

QComboBox* KrigeDialog::methodCombo() const {
    return d_->method;
}

QComboBox* KrigeDialog::modelCombo() const {
    return d_->model;
}

QDoubleSpinBox* KrigeDialog::nuggetSpin() const {
    return d_->nugget;
}

QDoubleSpinBox* KrigeDialog::sillSpin() const {
    return d_->sill;
}

QDoubleSpinBox* KrigeDialog::rangeSpin() const {
    return d_->range;
}

QPushButton* KrigeDialog::fitButton() const {
    return d_->fit;
}

QPushButton* KrigeDialog::runButton() const {
    return d_->run;
}

QPushButton* KrigeDialog::cancelButton() const {
    return d_->cancel;
}

QProgressBar* KrigeDialog::progressBar() const {
    return d_->progress;
}

}  // namespace seisview::app
