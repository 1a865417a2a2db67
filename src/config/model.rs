//! The study-file side of a study model: what the parser and the validation
//! of `[study]` and `[analysis]` need to know about the model a file names.
//!
//! A model (see `crate::models`) owns one top-level table named after it
//! (`[NAME]`). The parser hands that table to the model's [`ModelSchema`],
//! which deserialises it into its own type (a [`ModelTable`]) with the spans of
//! the file intact, so an error in the table names the file, the field and its
//! line like every other error. The file keeps the table type-erased; the model
//! gets it back with [`crate::config::StudyFile::model_table`].
//!
//! The list of models ([`ModelCatalog`]) is handed to the parser by the layer
//! that holds the models (`crate::models::registry`): this layer knows no
//! model by name.

use std::any::Any;
use std::fmt;

use super::{Checker, ConfigError, StudyFile};

/// A model's own table of the study file (`[NAME]`), after deserialisation.
pub trait ModelTable: fmt::Debug + Clone + PartialEq + Send + Sync + 'static {
    /// Checks ranges and consistency with the rest of `file`; an error names
    /// the field (a dotted path starting with the table's name) and its line.
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError>;
}

/// A [`ModelTable`] of any type (object safe).
trait AnyTable: fmt::Debug + Send + Sync {
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError>;
    fn clone_box(&self) -> Box<dyn AnyTable>;
    fn same(&self, other: &dyn AnyTable) -> bool;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: ModelTable> AnyTable for T {
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        ModelTable::validate(self, ck, file)
    }
    fn clone_box(&self) -> Box<dyn AnyTable> {
        Box::new(self.clone())
    }
    fn same(&self, other: &dyn AnyTable) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// One model table of a parsed file, its type erased.
#[derive(Debug)]
pub struct TableBox(Box<dyn AnyTable>);

impl TableBox {
    /// Wraps `table`.
    pub fn new<T: ModelTable>(table: T) -> TableBox {
        TableBox(Box::new(table))
    }

    /// The table as `T`, when it is one.
    pub fn get<T: 'static>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref()
    }

    /// The table as a mutable `T`, when it is one.
    pub fn get_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.0.as_any_mut().downcast_mut()
    }

    pub(super) fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        self.0.validate(ck, file)
    }
}

impl Clone for TableBox {
    fn clone(&self) -> Self {
        TableBox(self.0.clone_box())
    }
}

impl PartialEq for TableBox {
    fn eq(&self, other: &Self) -> bool {
        self.0.same(other.0.as_ref())
    }
}

/// What the study file needs to know about one model.
pub trait ModelSchema: Sync {
    /// The model's name: the value of `[study] model` that selects it and the
    /// name of its table (`[NAME]`).
    fn name(&self) -> &'static str;

    /// Deserialises the model's table from `value` (the value of the
    /// top-level key [`ModelSchema::name`], with the file's spans).
    fn parse_table(&self, value: toml::de::ValueDeserializer<'_>) -> Result<TableBox, toml::de::Error>;

    /// The column naming the participant in the analysed table: what
    /// `[analysis] subject` must be.
    fn subject_column(&self) -> &'static str;

    /// The metric columns of the analysed table: what `[analysis] metrics`
    /// may name.
    fn metric_columns(&self) -> &'static [&'static str];

    /// Text columns of the analysed table that can be factors of an
    /// analysis (`[analysis] within`/`between`) besides the study's own
    /// manipulated factors (`[study.conditions]`, `[[study.factors]]`): a
    /// participant attribute such as gender. None by default.
    fn factor_columns(&self) -> &'static [&'static str] {
        &[]
    }

    /// The JSON Schema of the model's table, derived from the type
    /// [`ModelSchema::parse_table`] reads (`generator.subschema_for::<T>()`
    /// with `T: schemars::JsonSchema`); `study schema` puts it under the
    /// table's name ([`super::schema`]).
    fn table_schema(&self, generator: &mut schemars::SchemaGenerator) -> schemars::Schema;
}

/// The models a study file may name.
pub trait ModelCatalog: Sync {
    /// Every model, in a fixed order (the order error messages list them in).
    fn schemas(&self) -> Vec<&'static dyn ModelSchema>;

    /// The model called `name`.
    fn schema(&self, name: &str) -> Option<&'static dyn ModelSchema> {
        self.schemas().into_iter().find(|s| s.name() == name)
    }

    /// The models' names, in order.
    fn names(&self) -> Vec<&'static str> {
        self.schemas().iter().map(|s| s.name()).collect()
    }

    /// The shipped study files of every model, in order
    /// ([`super::shipped`]: found by name from any folder).
    fn shipped(&self) -> Vec<super::shipped::Shipped> {
        Vec::new()
    }
}

/// The catalog a file was parsed with (compared as equal whatever it is: it
/// is where the file's tables came from, not part of the file).
#[derive(Clone, Copy, Default)]
pub(super) struct CatalogRef(pub(super) Option<&'static dyn ModelCatalog>);

impl fmt::Debug for CatalogRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(c) => write!(f, "CatalogRef({:?})", c.names()),
            None => f.write_str("CatalogRef(None)"),
        }
    }
}

impl PartialEq for CatalogRef {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
