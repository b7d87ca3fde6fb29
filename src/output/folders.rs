//! The output folders and the name of every file in them: a run's (also a sweep case's), a
//! sweep's and a calibration's. The runner, the sweep, the calibration and the command line
//! ask these for their paths and join none themselves.

use crate::units::to_kpa;
use std::path::{Path, PathBuf};

/// A run's output folder (`loess-dem run`, or one case of a sweep).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFolder(PathBuf);

impl RunFolder {
    /// The run folder at `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        RunFolder(root.into())
    }

    /// The folder itself.
    pub fn root(&self) -> &Path {
        &self.0
    }

    /// Where a run (or a sweep) of the scene named `name` writes by default: `out/<name>/`.
    pub fn default_root(name: &str) -> PathBuf {
        Path::new("out").join(name)
    }

    /// `scene.resolved.ron`: the scene with every default filled in.
    pub fn scene(&self) -> PathBuf {
        self.0.join("scene.resolved.ron")
    }

    /// `error.txt`: why a sweep's case failed (before its summary, too: a genesis that
    /// could not reach its porosity, say), for the table that gathers the case folders.
    pub fn error(&self) -> PathBuf {
        self.0.join("error.txt")
    }

    /// `summary.json`.
    pub fn summary(&self) -> PathBuf {
        self.0.join("summary.json")
    }

    /// `curves.csv`: every test's records.
    pub fn curves(&self) -> PathBuf {
        self.0.join("curves.csv")
    }

    /// `parts/`: each test's records as it runs.
    pub fn parts(&self) -> PathBuf {
        self.0.join("parts")
    }

    /// The records of the test at `confining` \[Pa\] as it runs: `parts/curves_<σ3>kpa.csv`.
    pub fn part(&self, confining: f64) -> PathBuf {
        self.parts()
            .join(format!("curves_{}kpa.csv", to_kpa(confining)))
    }

    /// `specimen.csv`: the bonded specimen's grains.
    pub fn specimen(&self) -> PathBuf {
        self.0.join("specimen.csv")
    }

    /// `checkpoint/`.
    pub fn checkpoints(&self) -> PathBuf {
        self.0.join("checkpoint")
    }

    /// The bonded specimen's checkpoint.
    pub fn specimen_checkpoint(&self) -> PathBuf {
        self.checkpoints().join("specimen.bin")
    }

    /// The checkpoint of the specimen's packing under way (genesis, or an imported packing's
    /// relaxation), until the bonded specimen's is written.
    pub fn packing_checkpoint(&self) -> PathBuf {
        self.checkpoints().join("packing.bin")
    }

    /// The checkpoint of the test at `confining` \[Pa\].
    pub fn test_checkpoint(&self, confining: f64) -> PathBuf {
        (self.checkpoints()).join(format!("test_{}kpa.bin", to_kpa(confining)))
    }

    /// The ParaView series of the test at `confining` \[Pa\]: `vtk/test_<σ3>kpa/`.
    pub fn series(&self, confining: f64) -> PathBuf {
        self.0
            .join("vtk")
            .join(format!("test_{}kpa", to_kpa(confining)))
    }

    /// The particle file of the bonded specimen's checkpoint.
    pub fn specimen_snapshot(&self) -> PathBuf {
        self.0.join("snapshot_specimen.csv")
    }

    /// The particle file of the checkpoint of the test at `confining` \[Pa\].
    pub fn test_snapshot(&self, confining: f64) -> PathBuf {
        self.0
            .join(format!("snapshot_{}kpa.csv", to_kpa(confining)))
    }

    /// A figure of the run, without its extension (`stress_strain`, `volumetric`, `mohr`).
    pub fn figure(&self, stem: &str) -> PathBuf {
        self.0.join(stem)
    }
}

/// A sweep's output folder: one [`RunFolder`] per case, and the table.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFolder(PathBuf);

impl SweepFolder {
    /// The sweep folder at `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        SweepFolder(root.into())
    }

    /// The folder itself.
    pub fn root(&self) -> &Path {
        &self.0
    }

    /// The run folder of the case named `folder` (`case_000`).
    pub fn case(&self, folder: &str) -> RunFolder {
        RunFolder::new(self.0.join(folder))
    }

    /// `sweep.json`: the report.
    pub fn report(&self) -> PathBuf {
        self.0.join("sweep.json")
    }

    /// `sweep.csv`: the table.
    pub fn table(&self) -> PathBuf {
        self.0.join("sweep.csv")
    }

    /// `paper_table.csv`: a paper study's values beside the paper's.
    pub fn paper_table(&self) -> PathBuf {
        self.0.join("paper_table.csv")
    }

    /// A paper study's figure, without its extension (`paper_figure`).
    pub fn figure(&self, stem: &str) -> PathBuf {
        self.0.join(stem)
    }

    /// `slurm/`: the scripts, logs and record of the sweep's submissions to Slurm.
    pub fn slurm(&self) -> PathBuf {
        self.0.join("slurm")
    }

    /// `slurm/scene.ron`: the scene, its sweep included, that the tasks run.
    pub fn slurm_scene(&self) -> PathBuf {
        self.slurm().join("scene.ron")
    }

    /// `slurm/array.sh`: the job array of the unfinished cases.
    pub fn array_script(&self) -> PathBuf {
        self.slurm().join("array.sh")
    }

    /// `slurm/merge.sh`: the job that writes the table once the array is done.
    pub fn merge_script(&self) -> PathBuf {
        self.slurm().join("merge.sh")
    }

    /// `slurm/submission.json`: the last submission's jobs and each task's cases.
    pub fn submission(&self) -> PathBuf {
        self.slurm().join("submission.json")
    }

    /// The log of the array's task `task` of submission `round` (`slurm/r1_task_3.log`),
    /// or, with `None`, of its merge job (`slurm/r1_merge.log`).
    pub fn slurm_log(&self, round: usize, task: Option<usize>) -> PathBuf {
        match task {
            Some(k) => self.task_log(round, &k.to_string()),
            None => self.slurm().join(format!("r{round}_merge.log")),
        }
    }

    /// The logs of every task of submission `round`, as `sbatch --output` names them
    /// (`slurm/r1_task_%a.log`, `%a` the task's index).
    pub fn task_logs(&self, round: usize) -> PathBuf {
        self.task_log(round, "%a")
    }

    /// `slurm/r<round>_task_<task>.log`.
    fn task_log(&self, round: usize, task: &str) -> PathBuf {
        self.slurm().join(format!("r{round}_task_{task}.log"))
    }
}

/// A calibration's output folder.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationFolder(PathBuf);

impl CalibrationFolder {
    /// The calibration folder at `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        CalibrationFolder(root.into())
    }

    /// The folder itself.
    pub fn root(&self) -> &Path {
        &self.0
    }

    /// Where the calibration file `file` writes by default: `out/calibration/<file name>/`.
    pub fn default_root(file: &Path) -> PathBuf {
        Path::new("out/calibration").join(file.file_stem().unwrap_or_default())
    }

    /// `calibration.resolved.ron`: the calibration with every default filled in.
    pub fn calibration(&self) -> PathBuf {
        self.0.join("calibration.resolved.ron")
    }

    /// `scene.resolved.ron`: the base scene with every default filled in.
    pub fn scene(&self) -> PathBuf {
        self.0.join("scene.resolved.ron")
    }

    /// `lab.csv`: the lab curves as read.
    pub fn lab(&self) -> PathBuf {
        self.0.join("lab.csv")
    }

    /// `evaluations.csv`: every simulation, as it finished.
    pub fn evaluations(&self) -> PathBuf {
        self.0.join("evaluations.csv")
    }

    /// `calibration.json`: the report.
    pub fn report(&self) -> PathBuf {
        self.0.join("calibration.json")
    }

    /// The best point's curves at `seed`.
    pub fn best_curves(&self, seed: u64) -> PathBuf {
        self.0.join(format!("best_curves_seed{seed}.csv"))
    }

    /// `replicates/`: the curves of the specimens the noise is measured on.
    pub fn replicates(&self) -> PathBuf {
        self.0.join("replicates")
    }

    /// The curves of replicate `name` at `seed`, in [`Self::replicates`].
    pub fn replicate(&self, name: &str, seed: u64) -> PathBuf {
        self.replicates().join(format!("{name}_seed{seed}.csv"))
    }

    /// A figure, without its extension (`fit`, `misfit`, `posterior`).
    pub fn figure(&self, stem: &str) -> PathBuf {
        self.0.join(stem)
    }

    /// `cluster/packings/`: the packing store of the batches sent to a cluster, when the
    /// calibration names none (their points share the fit's specimens).
    pub fn cluster_packings(&self) -> PathBuf {
        self.0.join("cluster").join("packings")
    }

    /// The sweep folder of a batch of points sent to a cluster, named `name` (by what it
    /// holds): `cluster/<name>/`.
    pub fn batch(&self, name: &str) -> SweepFolder {
        SweepFolder::new(self.0.join("cluster").join(name))
    }
}
