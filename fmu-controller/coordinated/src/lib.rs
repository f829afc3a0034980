// coordinated controller cdylib
