//! Setplays and kick-offs as XML data (thesis §2.2.4, §3.2, ch. 4): the
//! language, declaration and definition files, validation and the executor.
