Header     header
string	   string
